// libFuzzer target for the whole `run` path, as app/main.cpp takes it: load_scene, the explicit
// step check, run_scene with the report on, into a fresh output directory. Arbitrary bytes must end
// in a complete output set or in a flexlink::Error (the one-line message the CLI prints). Any other
// exception, a crash, a leak or undefined behaviour (the target is built with ASan and UBSan) is a
// bug. After an Error the output directory must hold no file; after a success it must hold
// summary.json and no hidden (temporary) file.
//
// Three paths, by the input's length modulo 3 (the corpus stays plain scene files): 0 the run
// above; 1 the steady state (`flexlink steady` at kCycleSteps steps per revolution, with the report);
// 2 a sweep over two speeds (the scene's and 1.25 times it, one thread, kCycleAngles frozen angles,
// one mode, the report) — both on a scene whose drive is not at constant speed get it at 20 rad/s, as
// the golden outputs do. A `type: linkage` is also assembled as `flexlink assemble` does, at its start
// and at a crank angle taken from the input, with its first point flipped.
//
// To keep each input fast, scenes above kMaxPoints mass points in all or kMaxRevolutions crank
// revolutions are left out (tests/fuzz/FuzzLimits.hpp), and runs have their steps capped at
// kMaxSteps (the step count enters the run like any other input below the cap).
//   build-fuzz/fuzz_run -max_total_time=60 build-fuzz/corpus-run input tests/bad_inputs
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "analyses/Simulation.hpp"
#include "analyses/Stability.hpp"
#include "analyses/SteadyRun.hpp"
#include "core/Error.hpp"
#include "mechanisms/Linkage.hpp"
#include "tests/fuzz/FuzzLimits.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& scratch() {
  static const fs::path dir = [] {
    char d[] = "/tmp/flexlink-fuzz-run-XXXXXX";
    if (!mkdtemp(d)) std::abort();
    return fs::path(d);
  }();
  return dir;
}

constexpr double kMaxPoints = 120;
constexpr double kMaxRevolutions = 200;
constexpr long kMaxSteps = 120;
constexpr long kCycleSteps = 24;
constexpr int kCycleAngles = 4;

// flexlink assemble on a linkage: at the start, at an angle from the input, and with its first
// point's dyad flipped (an InputError when that point joins no two links).
void assemble(const flexlink::Scene& scene, std::size_t size) {
  const auto type = scene.mechanism.find("type");
  if (!type || type->text() != "linkage") return;
  const std::string form = scene.model.element == "hermite_fe" ? "hermite_fe" : scene.model.form;
  flexlink::assemble_linkage(scene.mechanism, form, std::nullopt, {});
  flexlink::assemble_linkage(scene.mechanism, form, 0.01 * static_cast<double>(size % 628), {});
  const auto points = scene.mechanism.find("points");
  if (points && points->is_map() && !points->keys().empty())
    flexlink::assemble_linkage(scene.mechanism, form, std::nullopt, {points->keys().front()});
}

void check_empty(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  for (const auto& e : fs::directory_iterator(out)) {
    std::fprintf(stderr, "fuzz_run: a failed run left %s behind\n", e.path().c_str());
    std::abort();
  }
}

void check_complete(const fs::path& out) {
  if (!fs::exists(out / "summary.json")) {
    std::fprintf(stderr, "fuzz_run: a successful run wrote no summary.json\n");
    std::abort();
  }
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename().string()[0] == '.') {
      std::fprintf(stderr, "fuzz_run: a successful run left %s behind\n", e.path().c_str());
      std::abort();
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path scene_file = scratch() / "scene.yaml", out = scratch() / "out";
  std::FILE* f = std::fopen(scene_file.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  std::error_code ec;
  fs::remove_all(out, ec);
  bool ran = false;
  try {
    flexlink::Scene scene = flexlink::load_scene(scene_file.string());
    if (flexlink::fuzz::total_mass_points(scene) > kMaxPoints) return 0;
    if (!(flexlink::fuzz::crank_revolutions(scene) <= kMaxRevolutions)) return 0;
    scene.steps = std::min(scene.steps, kMaxSteps);
    scene.dt_ = scene.t_end / static_cast<double>(scene.steps);
    const int mode = static_cast<int>(size % 3);
    try {
      assemble(scene, size);
    } catch (const flexlink::Error&) {
      // A linkage that cannot assemble, or a flip that does not apply: the run path says more.
    }
    if (mode == 0) {
      flexlink::require_stable_step(scene);
      flexlink::run_scene(scene, out, {}, true);
    } else {
      std::vector<std::string> overrides;
      if (scene.drive.law != "constant_speed") overrides.push_back("mechanism.drive={law: constant_speed, theta0_deg: 0, omega: 20}");
      const flexlink::Scene cycle = overrides.empty() ? scene : flexlink::load_scene(scene_file.string(), overrides);
      flexlink::CycleOptions o;
      o.steps_per_revolution = kCycleSteps;
      o.angles = kCycleAngles;
      o.modes = 1;
      o.report = true;
      if (mode == 1) {
        flexlink::steady_scene(cycle, out, o);
      } else {
        const double omega = flexlink::constant_speed(cycle);
        flexlink::SweepOptions so;
        so.speeds = {omega, 1.25 * omega};
        so.jobs = 1;
        so.cycle = o;
        so.harmonics = 3;
        flexlink::sweep_scene(scene_file.string(), overrides, out, so);
      }
    }
    ran = true;
  } catch (const flexlink::Error&) {
    // The expected outcome for a bad scene or a run that stops.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_run: an exception that is not a flexlink::Error escaped: %s\n", e.what());
    std::abort();
  }
  // A resonant speed of steady and sweep is an error after its set was written (summary.json with
  // the verdict, docs/cli.md): then the set must be complete.
  if (ran || (size % 3 != 0 && fs::exists(out / "summary.json", ec))) check_complete(out);
  else check_empty(out);
  return 0;
}

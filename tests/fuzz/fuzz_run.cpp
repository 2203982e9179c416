// libFuzzer target for the whole `run` path, as app/main.cpp takes it: load_scene, the explicit
// step check, run_scene with the report on, into a fresh output directory. Arbitrary bytes must end
// in a complete output set or in a flexlink::Error (the one-line message the CLI prints). Any other
// exception, a crash, a leak or undefined behaviour (the target is built with ASan and UBSan) is a
// bug. After an Error the output directory must hold no file; after a success it must hold
// summary.json and no hidden (temporary) file.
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
#include "core/Error.hpp"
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
    flexlink::require_stable_step(scene);
    flexlink::run_scene(scene, out, {}, true);
    ran = true;
  } catch (const flexlink::Error&) {
    // The expected outcome for a bad scene or a run that stops.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_run: an exception that is not a flexlink::Error escaped: %s\n", e.what());
    std::abort();
  }
  if (ran) check_complete(out);
  else check_empty(out);
  return 0;
}

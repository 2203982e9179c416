// libFuzzer target for the scene loader: arbitrary bytes as a scene file must end either in a
// scene and a built model or in a flexlink::Error (the one-line message the CLI prints). Any
// other exception, a crash, a leak or undefined behaviour (the target is built with ASan and
// UBSan) is a bug.
//   build-fuzz/fuzz_scene_loader -max_total_time=60 build-fuzz/corpus input tests/bad_inputs
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "core/Error.hpp"
#include "analyses/Simulation.hpp"
#include "tests/fuzz/FuzzLimits.hpp"

namespace {

// The scene goes through the same file path as in the CLI (load_scene reads a file).
const std::string& scratch_file() {
  static const std::string path = [] {
    char dir[] = "/tmp/flexlink-fuzz-XXXXXX";
    if (!mkdtemp(dir)) std::abort();
    return std::string(dir) + "/scene.yaml";
  }();
  return path;
}

// Models with many mass points are valid but slow to build, motions of many revolutions slow to
// evaluate (tests/fuzz/FuzzLimits.hpp): the fuzzer builds only models below this many points in
// total and evaluates them only over at most this many crank revolutions.
constexpr double kMaxPointsBuilt = 20000;
constexpr double kMaxRevolutions = 200;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_file();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    const flexlink::Scene scene = flexlink::load_scene(path);
    if (flexlink::fuzz::total_mass_points(scene) > kMaxPointsBuilt) return 0;
    flexlink::Model model = flexlink::build_model(scene);
    if (!(flexlink::fuzz::crank_revolutions(scene) <= kMaxRevolutions)) return 0;
    model.system->set_time(0.0);
    model.system->set_time(scene.t_end);
  } catch (const flexlink::Error&) {
    // The expected outcome for a bad scene.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_scene_loader: an exception that is not a flexlink::Error escaped: %s\n", e.what());
    std::abort();
  }
  return 0;
}

// Runs a scene through flexlink's C++ API: load_scene -> run_scene, then prints what it found.
//   consumer SCENE OUTDIR
#include <cstdio>
#include <exception>

#include "core/Error.hpp"
#include "analyses/Simulation.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer SCENE OUTDIR\n");
    return 2;
  }
  try {
    const flexlink::Scene scene = flexlink::load_scene(argv[1]);
    const flexlink::RunSummary r = flexlink::run_scene(scene, argv[2]);
    std::printf("consumer: %s, %d DOFs, %ld steps, solver %s\n", r.mechanism.c_str(), r.dofs, r.steps,
                r.solver.c_str());
    for (const auto& l : r.links)
      std::printf("consumer: %s max |v| = %.6e m at point %d\n", l.name.c_str(), l.max_deflection,
                  l.max_deflection_point);
    return r.links.empty() ? 1 : 0;
  } catch (const flexlink::Error& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: internal error: %s\n", e.what());
    return 1;
  }
}

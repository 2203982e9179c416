// flexlink command line. Exit codes: 0 success, 1 the run failed (kinematics or numerics),
// 2 bad input (scene file, --set, command line), 3 output could not be written.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "core/Error.hpp"
#include "core/Simulation.hpp"
#include "core/Stability.hpp"

namespace {

using namespace flexlink;

int report(const char* kind, const std::exception& e, int code) {
  std::fprintf(stderr, "flexlink: %s%s\n", kind, e.what());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flexlink: kineto-elastodynamics of planar linkages with flexible links"};
  app.set_version_flag("--version", std::string("flexlink ") + FLEXLINK_VERSION);
  app.require_subcommand(1);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");

  std::string scene_file, out_dir;
  std::vector<std::string> overrides;
  auto add_scene_args = [&](CLI::App* sub) {
    sub->add_option("scene", scene_file, "scene file (YAML)")->required();
    sub->add_option("--set", overrides, "override a scene key, e.g. --set time.steps=3000 (repeatable)");
  };
  CLI::App* run = app.add_subcommand("run", "run a scene and write its results");
  add_scene_args(run);
  run->add_option("-o,--out", out_dir, "output directory (default out/<scene name>/)");
  bool force = false;
  run->add_flag("--force", force, "run an explicit integrator even when dt exceeds its stable step");
  CLI::App* validate = app.add_subcommand("validate", "read and check a scene without running it");
  add_scene_args(validate);
  CLI::App* info = app.add_subcommand("info", "describe a scene: mechanism, DOFs, solver");
  add_scene_args(info);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    const Scene scene = load_scene(scene_file, overrides);
    if (*validate || *info) {
      Model model = build_model(scene);
      // Walk the rigid motion once: assembly and toggle problems surface here, not mid-run.
      const double dt = scene.t_end / static_cast<double>(scene.steps);
      for (long n = 0; n <= scene.steps; ++n) model.system->set_time(dt * static_cast<double>(n));
      if (*validate) {
        if (!quiet) fmt::print("{}: ok ({})\n", scene_file, model.mechanism->describe());
        return 0;
      }
      fmt::print("scene       {}\nmechanism   {}\nform        {}\nDOFs        {}\n", scene_file,
                 model.mechanism->describe(), scene.model.form, model.system->size());
      fmt::print("time        {} s in {} steps (dt = {:.6g} s)\nintegrator  {}\nsolver      {}\n", scene.t_end,
                 scene.steps, dt, model.integrator->name(), model.solver->name());
      const StabilityReport st = stability_report(scene);
      fmt::print("omega_max   {:.6g} rad/s at t = 0, {:.6g} rad/s over the motion (at t = {:.6g} s, {} samples)\n",
                 st.omega_max_start, st.omega_max, st.omega_max_time, st.samples);
      for (const ExplicitBound& b : st.explicit_bounds)
        fmt::print("stable dt   {:<20} {:.6g} s (omega dt <= {:.4g})\n", b.integrator, b.stable_dt, b.omega_dt);
      return 0;
    }
    const std::filesystem::path dir =
        out_dir.empty() ? std::filesystem::path("out") / scene.name : std::filesystem::path(out_dir);
    if (!force) require_stable_step(scene);
    const RunSummary r = run_scene(scene, dir);
    if (!quiet) {
      fmt::print("{}: {} steps of {:.6g} s, {} DOFs, {}, solver {}, {:.3f} s\n", scene_file, r.steps, r.dt, r.dofs,
                 r.integrator, r.solver, r.wall_seconds);
      for (const auto& l : r.links)
        fmt::print("  {:<8} max |v| = {:.6e} m at point {} (t = {:.6g} s){}\n", l.name, l.max_deflection,
                   l.max_deflection_point, l.max_deflection_t,
                   l.has_stress ? fmt::format(", max |stress| = {:.6e} Pa", l.max_stress) : "");
      fmt::print("  wrote {}\n", dir.string());
    }
    return 0;
  } catch (const InputError& e) {
    return report("", e, 2);
  } catch (const KinematicsError& e) {
    return report("", e, 1);
  } catch (const NumericalError& e) {
    return report("", e, 1);
  } catch (const Error& e) {
    return report("", e, 3);
  } catch (const std::exception& e) {
    return report("internal error: ", e, 1);
  }
}

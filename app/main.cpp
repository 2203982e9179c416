// flexlink command line (docs/cli.md). Exit codes:
//   0   success
//   1   the run failed (the linkage cannot assemble or hits a toggle during the motion, or the
//       numerical solution broke down)
//   2   bad input (scene file, --set, command line)
//   3   an output could not be written
//   130 interrupted (SIGINT/SIGTERM): the run stopped after a whole step, no partial file was kept
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "core/Error.hpp"
#include "output/Report.hpp"
#include "analyses/Simulation.hpp"
#include "mechanisms/FourBar.hpp"
#include "analyses/Stability.hpp"

namespace {

using namespace flexlink;

// Set by the signal handler, read between steps. A signal handler can only talk to the program
// through such a flag; it is the CLI's only global.
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_signal(int sig) {
  g_stop_signal = sig;
  // A second signal ends the process at once (the partial files keep their hidden .partial names).
  std::signal(sig, SIG_DFL);
}

class Interrupted : public Error {
 public:
  using Error::Error;
};

void check_interrupt(long step, double t) {
  if (g_stop_signal)
    throw Interrupted(fmt::format("interrupted by {} at step {} (t = {:.6g} s); no output of this run was kept",
                                  g_stop_signal == SIGINT ? "SIGINT" : "SIGTERM", step, t));
}

int report(const char* kind, const std::exception& e, int code) {
  std::fprintf(stderr, "flexlink: %s%s\n", kind, e.what());
  return code;
}

// Progress on stderr, only when stderr is a terminal and the run has taken more than a second:
// steps, simulated time and the estimated time left. Erased when done.
class Progress {
 public:
  Progress(long steps, double t_end, bool enabled)
      : steps_(steps), t_end_(t_end), enabled_(enabled && isatty(STDERR_FILENO)),
        start_(std::chrono::steady_clock::now()), last_(start_) {}
  ~Progress() { clear(); }

  void update(long step) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0 || (shown_ && now - last_ < std::chrono::milliseconds(100))) return;
    last_ = now;
    shown_ = true;
    const double fraction = steps_ > 0 ? static_cast<double>(step) / static_cast<double>(steps_) : 1.0;
    const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0.0;
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    fmt::print(stderr, "\r[{}{}] step {}/{}  t = {:.4g}/{:.4g} s  ETA {:.0f} s   ", std::string(filled, '#'),
               std::string(width - filled, '.'), step, steps_, fraction * t_end_, t_end_, eta);
    std::fflush(stderr);
  }
  void clear() {
    if (shown_) {
      fmt::print(stderr, "\r{:80}\r", "");
      std::fflush(stderr);
      shown_ = false;
    }
  }

 private:
  long steps_;
  double t_end_;
  bool enabled_, shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// Walks the rigid motion at every step: assembly and toggle problems surface before any output.
void walk_motion(const Scene& scene, Model& model) {
  const double dt = scene.dt();
  for (long n = 0; n <= scene.steps; ++n) {
    if (n % 1024 == 0) check_interrupt(n, dt * static_cast<double>(n));
    model.system->set_time(dt * static_cast<double>(n));
  }
}

void print_info(const std::string& scene_file, const Scene& scene, Model& model) {
  const double dt = scene.dt();
  const Mechanism& m = *model.mechanism;
  fmt::print("scene        {}\n", scene_file);
  fmt::print("mechanism    {}\n", m.describe());
  if (const auto* fb = dynamic_cast<const FourBar*>(&m)) {
    const double crank = fb->link(0).length, coupler = fb->link(1).length, rocker = fb->link(2).length;
    fmt::print("grashof      {}\n", grashof_class(crank, coupler, rocker, fb->ground()));
  }
  fmt::print("form         {}\n", scene.model.form);
  std::string per_link;
  for (int k = 0; k < model.system->element_count(); ++k)
    per_link += fmt::format("{}{} {}", k ? ", " : "", model.system->element(k).name(), model.system->element(k).dofs());
  fmt::print("dofs         {} ({})\n", model.system->size(), per_link);
  fmt::print("time         {} s in {} steps (dt = {:.6g} s)\n", scene.t_end, scene.steps, dt);
  fmt::print("integrator   {}\n", model.integrator->name());
  model.solver->analyze(model.system->pattern());  // auto decides from the pattern
  fmt::print("solver       {}\n", model.solver->name());
  const StabilityReport st = stability_report(scene, model);
  fmt::print("omega_max    {:.6g} rad/s at t = 0, {:.6g} rad/s over the motion (at t = {:.6g} s, {} samples)\n",
             st.omega_max_start, st.omega_max, st.omega_max_time, st.samples);
  for (const ExplicitBound& b : st.explicit_bounds)
    fmt::print("stable_dt    {:<20} {:.6g} s (omega dt <= {:.4g})\n", b.integrator, b.stable_dt, b.omega_dt);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flexlink: kineto-elastodynamics of planar linkages with flexible links"};
  app.set_version_flag("--version", std::string("flexlink ") + FLEXLINK_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 ok, 1 run failed (kinematics, numerics), 2 bad input, 3 output not written, "
             "130 interrupted. See docs/cli.md.");
  bool quiet = false, write_report = false;
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");

  std::string scene_file, out_dir;
  std::vector<std::string> overrides;
  auto add_scene_args = [&](CLI::App* sub) {
    sub->add_option("scene", scene_file, "scene file (YAML)")->required();
    sub->add_option("--set", overrides,
                    "override a scene key, typed like the YAML: --set time.steps=3000 (repeatable)");
    sub->add_flag("-q,--quiet", quiet, "print nothing but errors");
  };
  CLI::App* run = app.add_subcommand("run", "run a scene and write its results");
  add_scene_args(run);
  run->add_option("-o,--out", out_dir, "output directory (default out/<scene name>/)");
  run->add_flag("--report", write_report, "also write report.html (plots and an animation) into the output directory");
  bool force = false;
  run->add_flag("--force", force, "run an explicit integrator even when dt exceeds its stable step");
  CLI::App* validate = app.add_subcommand("validate", "read and check a scene (and its whole rigid motion) without running it");
  add_scene_args(validate);
  CLI::App* info = app.add_subcommand("info", "describe a scene: mechanism, Grashof class, DOFs, time step, solver");
  add_scene_args(info);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "flexlink: %s (see flexlink --help)\n", e.what());
    return 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const Scene scene = load_scene(scene_file, overrides);
    if (*validate || *info) {
      Model model = build_model(scene);
      Report::check_options(scene, *model.system);
      walk_motion(scene, model);
      if (*validate) {
        if (!quiet) fmt::print("{}: ok ({})\n", scene_file, model.mechanism->describe());
        return 0;
      }
      print_info(scene_file, scene, model);
      return 0;
    }
    const std::filesystem::path dir =
        out_dir.empty() ? std::filesystem::path("out") / scene.name : std::filesystem::path(out_dir);
    Model model = build_model(scene);  // once: the stability check and the run share it
    if (!force) require_stable_step(scene, model);
    Progress progress(scene.steps, scene.t_end, !quiet);
    const double dt = scene.dt();
    const RunSummary r = run_scene(
        scene, model, dir,
        [&](long step) {
          check_interrupt(step, dt * static_cast<double>(step));
          progress.update(step);
        },
        write_report);
    progress.clear();
    if (!quiet) {
      fmt::print("{}: {} steps of {:.6g} s, {} DOFs, {}, solver {}, {:.3f} s\n", scene_file, r.steps, r.dt, r.dofs,
                 r.integrator, r.solver, r.wall_seconds);
      for (const auto& l : r.links)
        if (l.rigid)
          fmt::print("  {:<8} rigid\n", l.name);
        else
          fmt::print("  {:<8} max |v| = {:.6e} m at point {} (t = {:.6g} s){}\n", l.name, l.max_deflection,
                     l.max_deflection_point, l.max_deflection_t,
                     l.has_stress ? fmt::format(", max |stress| = {:.6e} Pa", l.max_stress) : "");
      fmt::print("  wrote {}\n", dir.string());
    }
    return 0;
  } catch (const Interrupted& e) {
    return report("", e, 130);
  } catch (const InputError& e) {
    return report("", e, 2);
  } catch (const KinematicsError& e) {
    return report("", e, 1);
  } catch (const NumericalError& e) {
    return report("", e, 1);
  } catch (const Error& e) {
    return report("", e, 3);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "flexlink: out of memory (reduce mass_points or time.steps)\n");
    return 1;
  } catch (const std::exception& e) {
    return report("internal error: ", e, 1);
  }
}

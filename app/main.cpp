// flexlink command line (docs/cli.md). Exit codes:
//   0   success
//   1   the run failed (the linkage cannot assemble or hits a toggle during the motion, or the
//       numerical solution broke down)
//   2   bad input (scene file, --set, command line)
//   3   an output could not be written
//   130 interrupted (SIGINT; 143 for SIGTERM): the run stopped after a whole step, no partial file was kept
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <optional>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>

#include "core/Error.hpp"
#include "output/Recorder.hpp"
#include "output/Report.hpp"
#include "analyses/Simulation.hpp"
#include "mechanisms/FourBar.hpp"
#include "analyses/MotionWatch.hpp"
#include "analyses/SceneChecks.hpp"
#include "mechanisms/Linkage.hpp"
#include "analyses/CrankRange.hpp"
#include "analyses/FrozenModes.hpp"
#include "analyses/LowestModes.hpp"
#include "analyses/Stability.hpp"
#include "analyses/Warnings.hpp"
#include "analyses/Accuracy.hpp"
#include "analyses/RunAccuracy.hpp"
#include "analyses/Analysis.hpp"
#include "analyses/SteadyRun.hpp"
#include "analyses/Fatigue.hpp"
#include "app/CountOption.hpp"
#include "app/SpeedRange.hpp"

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

// The same between the steps of a phase before any output exists (set-up, the stability analysis,
// eigen solves): `what` names the phase and where it was.
void check_interrupt(const std::string& what) {
  if (g_stop_signal)
    throw Interrupted(fmt::format("interrupted by {} {}; nothing was written",
                                  g_stop_signal == SIGINT ? "SIGINT" : "SIGTERM", what));
}

// Interrupt checks between the instants of the stability analysis (analyses/Stability).
SampleCallback stability_interrupt(const Scene& scene) {
  const long samples = std::min<long>(scene.steps, 2000) + 1;
  return [samples](long k, double t) {
    check_interrupt(fmt::format("during the stability analysis (instant {} of {}, t = {:.6g} s)", k + 1, samples, t));
  };
}

// Interrupt checks inside the resolution check's eigen solves (analyses/Warnings).
std::function<void()> resolution_interrupt() {
  return [] { check_interrupt("during the eigen solves of the resolution check"); };
}

// One line on stderr: whatever a message echoes (a file name, a value) has its control characters
// escaped by printable(), so a newline in an input never splits the line.
int report(const char* kind, const std::exception& e, int code) {
  const std::string what = e.what();
  std::fprintf(stderr, "flexlink: %s%s\n", kind, printable(what, what.size()).c_str());
  return code;
}

// `flexlink bogus scene.yaml`: CLI11 would only say that two arguments were not expected; name the
// word and the commands there are instead.
bool unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string word = argv[1];
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->check_name(word)) return false;
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  std::fprintf(stderr, "flexlink: unknown command '%s'; commands: %s (see flexlink --help)\n",
               printable(word).c_str(), names.c_str());
  return true;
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
  MotionWatch toggles(*model.mechanism);  // and between the steps, as run does
  for (long n = 0; n <= scene.steps; ++n) {
    if (g_stop_signal) check_interrupt(fmt::format("while checking the motion (step {}, t = {:.6g} s)", n, dt * static_cast<double>(n)));
    model.system->set_time(dt * static_cast<double>(n));
    toggles.observe(model.system->rigid());
  }
}

// `info` on a motion that fails: the last step that passed and the failure (empty when none).
struct MotionCheck {
  double t_good = 0;
  std::string failure;
};
MotionCheck check_motion(const Scene& scene, Model& model) {
  const double dt = scene.dt();
  MotionWatch toggles(*model.mechanism);
  MotionCheck r;
  for (long n = 0; n <= scene.steps; ++n) {
    if (g_stop_signal) check_interrupt(fmt::format("while checking the motion (step {}, t = {:.6g} s)", n, dt * static_cast<double>(n)));
    try {
      model.system->set_time(dt * static_cast<double>(n));
      toggles.observe(model.system->rigid());
    } catch (const KinematicsError& e) {
      r.failure = e.what();
      return r;
    }
    r.t_good = dt * static_cast<double>(n);
  }
  return r;
}

// `info` on a `type: linkage` that cannot assemble at t = 0 (its constructor refuses it): what its
// topology gives (bodies, joints, loops, four-bar classes), the crank angles where it closes from
// its drawing, and why it cannot start.
void print_unassembled_linkage(const std::string& scene_file, const Scene& scene, const std::string& failure) {
  const std::string form = scene.model.element == "hermite_fe" ? "hermite_fe" : scene.model.form;
  const std::unique_ptr<LinkageKinematics> kin = unassembled_linkage(scene.mechanism, form);
  fmt::print("scene        {}\n", scene_file);
  fmt::print("mechanism    linkage, {} bodies, {} joints, {} loop{}, mobility {}, driven joint {}\n", kin->body_count(),
             kin->spec().joints.size(), kin->loop_count(), kin->loop_count() == 1 ? "" : "s", kin->mobility(),
             kin->spec().driven_joint);
  fmt::print("{}", kin->topology_text());
  check_interrupt("while reading the scene");
  const double theta0 = make_drive_law(scene.mechanism.at("drive"))->at(0.0).theta;
  fmt::print("crank range  {}\n", describe(crank_ranges(
                                        [&](double theta) {
                                          if (g_stop_signal) check_interrupt("while finding the crank range");
                                          return kin->assembles_at(theta);
                                        },
                                        theta0)));
  fmt::print("start        {}\n", printable(failure, 1000));
  fmt::print("run          refused: the linkage cannot assemble at t = 0 (check the link lengths against the crank "
             "range above; `flexlink assemble` prints the assembled points)\n");
}

// `flexlink info`: describes the scene, also a linkage that cannot start or cannot make its whole
// motion (then with the crank's reachable range and where the motion stops). Exit 0 whenever the
// scene could be read; what run would refuse is said in the lines "start" and "motion".
void print_info(const std::string& scene_file, Scene scene, bool quiet) {
  std::unique_ptr<MechanismParts> parts;
  try {
    parts = build_mechanism(scene);
  } catch (const InputError& e) {
    // A linkage that cannot assemble is refused by its constructor (an InputError at `mechanism`);
    // one whose topology is wrong, or any other bad input, is refused again by unassembled_linkage.
    const auto type = scene.mechanism.find("type");
    if (!type || type->text() != "linkage") throw;
    // Only an assembly failure is described: a linkage whose loops close at its start was refused
    // for another reason (a finite-element restriction, an element key), which stays bad input.
    bool closes = true;
    try {
      const std::string form = scene.model.element == "hermite_fe" ? "hermite_fe" : scene.model.form;
      assemble_linkage(scene.mechanism, form, std::nullopt, {});
    } catch (const InputError&) {
      closes = false;
    }
    if (closes) throw;
    print_unassembled_linkage(scene_file, scene, e.what());
    return;
  }
  const Mechanism& m = *parts->mechanism;
  fmt::print("scene        {}\n", scene_file);
  fmt::print("mechanism    {}\n", m.describe());
  if (const auto* fb = dynamic_cast<const FourBar*>(&m)) {
    const double crank = fb->link(0).length, coupler = fb->link(1).length, rocker = fb->link(2).length;
    const double ground = fb->ground(), longest = std::max({crank, coupler, rocker, ground});
    const double sum = crank + coupler + rocker + ground;
    if (longest >= sum - longest)
      fmt::print("grashof      none: the loop cannot close (the longest link, {:.6g} m, is not shorter than the "
                 "other three together, {:.6g} m)\n", longest, sum - longest);
    else
      fmt::print("grashof      {}\n", grashof_class(crank, coupler, rocker, fb->ground()));
  }
  if (const auto* lk = dynamic_cast<const Linkage*>(&m)) fmt::print("{}", lk->topology_text());
  check_interrupt("while reading the scene");
  fmt::print("crank range  {}\n", describe(crank_ranges(m)));
  {
    RigidState start;
    try {
      m.evaluate(0.0, start);
    } catch (const KinematicsError& e) {
      fmt::print("start        {}\n", printable(e.what(), 1000));
      fmt::print("run          refused: the linkage cannot start (set mechanism.drive.theta0_deg inside the "
                 "crank range, or change the lengths)\n");
      return;
    }
  }
  Model model = build_model(scene);
  check_interrupt("while setting up the model");
  if (const LoadSet* loads = model.mechanism->loads()) {  // mechanism.loads, mechanism.springs
    std::vector<std::string> items;
    for (const ProcessLoad& l : loads->loads())
      items.push_back(fmt::format("{} ({} on {})", l.name, l.torque ? "torque" : "force",
                                  loads->bodies().bodies[l.at.body].name));
    for (const SpringDamper& sp : loads->springs()) items.push_back(sp.name + " (spring-damper)");
    std::string text;
    for (const std::string& i : items) text += (text.empty() ? "" : ", ") + i;
    fmt::print("loads        {}\n", printable(text, 1000));
  }
  provisional_steps(scene, model);  // time.steps: auto: the first guess (run refines it)
  const double dt = scene.dt();
  check_outputs(scene, *model.system);  // the report's options, output.links / output.points
  const MotionCheck motion = check_motion(scene, model);
  if (!motion.failure.empty())
    fmt::print("motion       {}\nrun          refused: the motion stops after t = {:.6g} s; the analysis below "
               "covers 0 .. {:.6g} s\n", printable(motion.failure, 1000), motion.t_good, motion.t_good);
  if (!quiet) {
    for (const std::string& w : input_warnings(scene))
      std::fprintf(stderr, "flexlink: warning: %s\n", printable(w, w.size()).c_str());
    for (const std::string& w : drawing_warnings(scene, model))
      std::fprintf(stderr, "flexlink: warning: %s\n", printable(w, w.size()).c_str());
  }
  fmt::print("form         {}\n", scene.model.form);
  std::string per_link;
  for (int k = 0; k < model.system->element_count(); ++k)
    per_link += fmt::format("{}{} {}", k ? ", " : "", model.system->element(k).name(), model.system->element(k).dofs());
  fmt::print("dofs         {} ({})\n", model.system->size(), per_link);
  fmt::print("time         {} s in {} steps (dt = {:.6g} s){}\n", scene.t_end, scene.steps, dt,
             scene.steps_automatic ? fmt::format(", automatic: the first guess for accuracy {:g}, which run refines",
                                                 accuracy_spec(scene).target)
                                   : std::string());
  fmt::print("integrator   {}\n", model.integrator->name());
  model.solver->analyze(model.system->pattern());  // auto decides from the pattern
  fmt::print("solver       {}\n", model.solver->name());
  const StabilityReport st =
      stability_report(scene, model, stability_interrupt(scene), motion.failure.empty() ? -1.0 : motion.t_good);
  fmt::print("omega_max    {:.6g} rad/s at t = 0, {:.6g} rad/s over the motion (at t = {:.6g} s, {} samples)\n",
             st.omega_max_start, st.omega_max, st.omega_max_time, st.samples);
  std::size_t width = 0;
  for (const ExplicitBound& b : st.explicit_bounds) width = std::max(width, b.integrator.size());
  for (const ExplicitBound& b : st.explicit_bounds)
    fmt::print("stable_dt    {:<{}} {:.6g} s (omega dt <= {:.4g}; {} steps at least)\n", b.integrator, width, b.stable_dt,
               b.omega_dt, b.stable_dt > 0 ? fmt::format("{:.0f}", std::ceil(scene.t_end / b.stable_dt)) : "-");
  std::string unconditional;
  for (const std::string& key : st.unconditional) unconditional += (unconditional.empty() ? "" : ", ") + key;
  if (!unconditional.empty()) fmt::print("stable_dt    any dt (unconditionally stable or step-controlled): {}\n", unconditional);
  if (!st.unconditional_note.empty()) fmt::print("             {}\n", st.unconditional_note);
  // First natural frequency of each elastic block frozen at t = 0 (analyses/FrozenModes: banded
  // dsbgvx above its dense limit, so a 20 000-point link costs one band reduction).
  check_interrupt("before the eigen solve at t = 0");
  model.system->set_time(0.0);
  ModesOptions first;
  first.count = 1;
  const ModesRun checked{[] { check_interrupt("during the eigen solve at t = 0"); }, false};
  for (const BlockModes& b : frozen_modes(*model.system, first, checked)) {
    const std::string names = model.system->elements_name(b.block.offset, b.block.size);
    // The stiffness of a very fine lumped link spans more than double precision holds.
    const double lambda1 = b.omega[0] * std::abs(b.omega[0]);
    const double resolution = eigenvalue_resolution(*model.system, b.block);
    if (std::abs(lambda1) < resolution)
      fmt::print("frequency    {:<8} not resolved in double precision: rounding in K moves it by up to about "
                 "{:.3g} rad/s (lambda_max / |lambda_1| above 4.5e13); fewer mass points resolve it\n",
                 names, std::sqrt(resolution / 100));
    else
      fmt::print("frequency    {:<8} {:.6g} rad/s ({:.6g} Hz) at t = 0\n", names, b.omega[0],
                 b.omega[0] / (2 * 3.14159265358979323846));
  }
}

// A point name as a YAML key: bare when it is plain, else double-quoted with escapes.
std::string yaml_key(const std::string& name) {
  bool plain = !name.empty();
  for (char c : name) plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  if (plain && !std::isdigit(static_cast<unsigned char>(name[0])) && name[0] != '-' && name[0] != '.') return name;
  std::string out = "\"";
  for (char c : name) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// `flexlink assemble`: every point of the linkage assembled at the crank angle, as the `points:`
// map of `mechanism:` (indented for it); comments name the angle and how far the drawing moved.
void print_assembly(const std::string& scene_file, const Scene& scene, std::optional<double> crank_deg,
                    const std::vector<std::string>& flips) {
  const auto type = scene.mechanism.find("type");
  if (!type || type->text() != "linkage")
    (type ? *type : scene.mechanism)
        .fail("assemble works on a `type: linkage` (the other mechanisms assemble from their lengths and `branch`)");
  const std::string form = scene.model.element == "hermite_fe" ? "hermite_fe" : scene.model.form;
  constexpr double to_rad = 3.14159265358979323846 / 180;
  const LinkageAssembly a = assemble_linkage(scene.mechanism, form,
                                             crank_deg ? std::optional<double>(*crank_deg * to_rad) : std::nullopt, flips);
  fmt::print("# {}: assembled from the link lengths at crank angle {:.12g} deg (driven joint {}), on the branch nearest "
             "the drawing{}\n",
             printable(scene_file, 1000), a.theta / to_rad, printable(a.driven_joint), flips.empty() ? "" : " with flipped dyads");
  std::vector<std::string> moved;
  for (const PointShift& p : a.shifts)
    if (p.distance > 1e-6 * a.longest) moved.push_back(fmt::format("{} {:.4g} m", printable(p.name), p.distance));
  if (!moved.empty())
    fmt::print("# moved from the drawing (at its own crank angle): {}\n", fmt::join(moved, ", "));
  fmt::print("  points:\n");
  for (const auto& [name, at] : a.points) fmt::print("    {}: [{:.12g}, {:.12g}]\n", yaml_key(name), at.x(), at.y());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flexlink: kineto-elastodynamics of planar linkages with flexible links"};
  app.set_version_flag("--version", std::string("flexlink ") + FLEXLINK_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 ok, 1 run failed (kinematics, numerics), 2 bad input, 3 output not written, "
             "130 interrupted (143: SIGTERM). See docs/cli.md.");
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
  validate->add_flag("--force", force, "accept an explicit integrator's dt above its stable step, as run --force does");
  CLI::App* info = app.add_subcommand("info", "describe a scene: mechanism, Grashof class, DOFs, time step, solver");
  add_scene_args(info);
  // The assembled points of a `type: linkage` (mechanisms/Linkage assemble_linkage), as YAML.
  CLI::App* assemble = app.add_subcommand("assemble", "print a linkage's points assembled from its link lengths, as YAML to "
                                                      "paste into the scene");
  add_scene_args(assemble);
  double crank_angle_deg = 0;
  std::vector<std::string> flips;
  assemble->add_option("--crank-angle", crank_angle_deg, "drive angle in degrees (default: the drive's at t = 0)");
  assemble->add_option("--flip", flips, "a point joining two links: assemble its dyad on the other branch (repeatable)");
  // The constant-speed analyses: the entries of analyses() (analyses/Analysis, docs/analyses.md).
  CycleOptions cycle;
  SweepOptions sweep_options;
  std::string speed_range;
  auto add_cycle_args = [&](CLI::App* sub, bool shooting) {
    add_scene_args(sub);
    sub->add_option("-o,--out", out_dir, "output directory (default out/<scene name>/<subcommand>/)");
    if (shooting)
      sub->add_option("--steps-per-rev", cycle.steps_per_revolution,
                      "time steps per revolution (default: the scene's dt, rounded)")->transform(decimal_count(1, 2000000000));
    sub->add_option("--modes", cycle.modes, "frequencies per link (default 3)")->transform(decimal_count(1, 1000));
    sub->add_option("--angles", cycle.angles, "frozen crank angles per revolution (default 72)")->transform(decimal_count(1, 100000));
    sub->add_flag("--report", cycle.report, "also write report.html (plots) into the output directory");
  };
  std::vector<std::pair<const Analysis*, CLI::App*>> commands;
  for (const auto& a : analyses()) {
    CLI::App* sub = app.add_subcommand(a->name(), a->help());
    add_cycle_args(sub, a->shooting());
    commands.emplace_back(a.get(), sub);
  }
  CLI::App* sweep = app.get_subcommand("sweep");
  sweep->add_option("--speed", speed_range, "FROM:TO:STEP in rad/s, or FROM:TO:STEPrpm")->required();
  sweep->add_option("--jobs", sweep_options.jobs, "parallel speeds (default 0: every core)")->transform(decimal_count(0, 4096));
  sweep->add_option("--harmonics", sweep_options.harmonics,
                    "crank harmonics k omega, k = 1..K, of the Campbell diagram (default 10)")->transform(decimal_count(1, 1000));
  // The fatigue life from the steady cycle (analyses/Fatigue, docs/fatigue.md).
  CLI::App* fatigue = app.add_subcommand("fatigue", "fatigue life and safety factors of every link from its steady cycle");
  add_scene_args(fatigue);
  fatigue->add_option("-o,--out", out_dir, "output directory (default out/<scene name>/fatigue/)");
  fatigue->add_option("--steps-per-rev", cycle.steps_per_revolution,
                      "time steps per revolution (default: the scene's dt, rounded)")->transform(decimal_count(1, 2000000000));
  fatigue->add_flag("--report", cycle.report, "also write report.html (the critical point's cycle, its rainflow "
                                             "histogram, the mean-stress diagram)");
  std::string fatigue_speeds;
  int fatigue_jobs = 0;
  fatigue->add_option("--speed", fatigue_speeds, "FROM:TO:STEP in rad/s, or FROM:TO:STEPrpm: the safety factor and life "
                                                 "against speed (fatigue_sweep.csv)");
  fatigue->add_option("--jobs", fatigue_jobs, "parallel speeds with --speed (default 0: every core)")->transform(decimal_count(0, 4096));

  if (unknown_command(app, argc, argv)) return 2;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "flexlink: %s (see flexlink --help)\n", printable(e.what(), 400).c_str());
    return 2;
  }
  const Analysis* chosen = nullptr;
  CLI::App* chosen_command = nullptr;
  for (const auto& [a, sub] : commands)
    if (*sub) chosen = a, chosen_command = sub;
  if ((*run || chosen || *fatigue) && out_dir.empty() &&
      ((*run && run->count("--out")) || (chosen && chosen_command->count("--out")) ||
       (*fatigue && fatigue->count("--out")))) {
    std::fprintf(stderr, "flexlink: --out: the output directory name is empty\n");
    return 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const Scene scene = load_scene(scene_file, overrides);
    check_interrupt("while reading the scene");
    if (*fatigue) {
      const std::filesystem::path dir =
          out_dir.empty() ? std::filesystem::path("out") / scene.name / "fatigue" : std::filesystem::path(out_dir);
      cycle.between_steps = [] {
        if (g_stop_signal) check_interrupt("during the fatigue analysis");
      };
      if (!fatigue_speeds.empty()) {
        const auto results = fatigue_sweep_scene(scene_file, overrides, dir, parse_speed_range(fatigue_speeds), fatigue_jobs, cycle);
        if (!quiet) fmt::print("{}: fatigue at {} speeds; wrote {}\n", scene_file, results.size(), dir.string());
        return 0;
      }
      const FatigueSummary f = fatigue_scene(scene, dir, cycle);
      const CycleSummary& r = f.cycle;
      auto life = [](const LinkFatigue& l) {
        if (!std::isfinite(l.life_revolutions)) return std::string("infinite life (every cycle below the endurance limit)");
        return fmt::format("life {:.3g} revolutions ({:.3g} h)", l.life_revolutions, l.life_hours);
      };
      if (!quiet) {
        fmt::print("{}: omega = {:.6g} rad/s ({:.6g} rpm), {} steps/rev, rho = {:.6g} ({}), mean stress {}\n", scene_file,
                   r.omega, r.omega * 30 / 3.14159265358979323846, r.steps, r.rho, r.verdict, f.mean_stress);
        for (const LinkFatigue& l : f.links)
          if (l.has_life)
            fmt::print("  {:<8} safety factor {:.4g} at point {} {} fibre (mean {:.4g} MPa, range {:.4g} MPa), {}; "
                       "yield safety factor {}\n",
                       l.name, l.min_safety_factor, l.critical_point, l.critical_top ? "top" : "bottom",
                       l.critical_mean * 1e-6, l.critical_range * 1e-6, life(l),
                       l.yield_strength > 0 ? fmt::format("{:.4g}", l.yield_safety_factor) : std::string("(no yield_strength)"));
        fmt::print("  wrote {}\n", dir.string());
        for (const LinkFatigue& l : f.links)
          if (l.has_life && l.yield_strength > 0 && l.yield_safety_factor < 1)
            std::fprintf(stderr, "flexlink: warning: link %s: max |stress| %.4g MPa exceeds the yield strength: the elastic "
                                 "model and the stress-life estimate do not hold there\n",
                         l.name.c_str(), l.max_abs_stress * 1e-6);
        if (r.verdict == "undamped-neutral")
          std::fprintf(stderr, "flexlink: warning: the scene has no damping: a start-up transient never decays, the lives "
                               "are those of the steady cycle alone\n");
      }
      for (const LinkFatigue& l : f.links)
        if (l.assessed && !l.has_life) {
          std::fprintf(stderr, "flexlink: link %s: %s\n", l.name.c_str(), no_life_reason(l).c_str());
          return 1;
        }
      return 0;
    }
    if (chosen) {
      const std::string what = chosen->name();
      const std::filesystem::path dir =
          out_dir.empty() ? std::filesystem::path("out") / scene.name / what : std::filesystem::path(out_dir);
      // Ctrl-C between the time steps of every revolution (the first, which builds the one-revolution
      // map, can take minutes) and between the frozen instants; nothing of this run is published
      // (output/OutputDirectory).
      AnalysisContext context{.scene = scene,
                              .scene_file = scene_file,
                              .overrides = overrides,
                              .out_dir = dir,
                              .cycle = cycle,
                              .sweep = sweep_options,
                              .cancel = CancelToken([] { return g_stop_signal != 0; },
                                                    [](const std::string& where) { check_interrupt(where); }),
                              .progress = {}};
      const bool tty = what == "sweep" && !quiet && isatty(STDERR_FILENO);
      if (what == "sweep") {
        context.sweep.speeds = parse_speed_range(speed_range);
        context.sweep.rpm = speed_range.size() >= 3 && speed_range.compare(speed_range.size() - 3, 3, "rpm") == 0;
        context.progress = [tty](int done, int total) {
          if (g_stop_signal) check_interrupt(fmt::format("during the sweep ({} of {} speeds done)", done, total));
          if (tty) fmt::print(stderr, "\rsweep: {}/{} speeds", done, total), std::fflush(stderr);
        };
      }
      chosen->check(context);
      const AnalysisResult r = chosen->run(context);
      if (tty) fmt::print(stderr, "\r{:40}\r", "");
      if (!quiet) {
        for (const std::string& line : r.lines) fmt::print("{}\n", line);
        for (const std::string& w : r.warnings)  // the accuracy's (analyses/Accuracy), the sweep's open cycles
          std::fprintf(stderr, "flexlink: warning: %s\n", printable(w, w.size()).c_str());
      }
      return 0;
    }
    if (*info) {
      print_info(scene_file, scene, quiet);
      return 0;
    }
    if (*assemble) {
      if (assemble->count("--crank-angle") && !(std::abs(crank_angle_deg) <= 1e6)) {
        std::fprintf(stderr, "flexlink: --crank-angle: %s is not an angle in degrees within +-1e6\n",
                     printable(fmt::format("{}", crank_angle_deg)).c_str());
        return 2;
      }
      print_assembly(scene_file, scene, assemble->count("--crank-angle") ? std::optional<double>(crank_angle_deg) : std::nullopt,
                     flips);
      return 0;
    }
    if (*validate) {
      Scene chosen = scene;
      Model model = build_model(chosen);
      check_interrupt("while setting up the model");
      provisional_steps(chosen, model);  // time.steps: auto: the first guess (run refines it)
      const Scene& scene = chosen;
      check_outputs(scene, *model.system);  // the report's options, output.links / output.points
      walk_motion(scene, model);
      // As run: an explicit step above the stable one is refused (unless --force).
      if (!force) require_stable_step(scene, model, stability_interrupt(scene));
      if (!quiet) {
        for (const std::string& w : input_warnings(scene))
          std::fprintf(stderr, "flexlink: warning: %s\n", printable(w, w.size()).c_str());
        for (const std::string& w : model_warnings(scene, model, resolution_interrupt()))  // as run prints them
          std::fprintf(stderr, "flexlink: warning: %s\n", printable(w, w.size()).c_str());
        fmt::print("{}: ok ({})\n", scene_file, model.mechanism->describe());
      }
      return 0;
    }
    const std::filesystem::path dir =
        out_dir.empty() ? std::filesystem::path("out") / scene.name : std::filesystem::path(out_dir);
    Scene chosen = scene;  // with the steps run chooses for time.steps: auto (analyses/RunAccuracy)
    Model model = build_model(chosen);  // once: the stability check and the run share it
    check_interrupt("while setting up the model");
    provisional_steps(chosen, model);
    if (!force) require_stable_step(chosen, model, stability_interrupt(chosen));
    // The step chosen for the accuracy target, and the coarser runs of the estimated errors.
    prepare_run_accuracy(chosen, model, [] {
      if (g_stop_signal) check_interrupt("during the accuracy's coarser runs");
    });
    // Warnings about the input and a forced step come before the run: a scene in millimetres, or a
    // forced step, that then explodes shows why next to the error; the others after it.
    std::vector<std::string> before = input_warnings(chosen);
    for (const std::string& w : drawing_warnings(chosen, model)) before.push_back(w);
    for (const std::string& w : forced_warnings(chosen, model)) before.push_back(w);
    model_warnings(chosen, model, resolution_interrupt());  // kept in the model for run_scene
    if (!quiet)
      for (const std::string& w : before) std::fprintf(stderr, "flexlink: warning: %s\n", printable(w, w.size()).c_str());
    Progress progress(chosen.steps, chosen.t_end, !quiet);
    const double dt = chosen.dt();
    const RunSummary r = run_scene(
        chosen, model, dir,
        [&](long step) {
          check_interrupt(step, dt * static_cast<double>(step));
          progress.update(step);
        },
        write_report);
    progress.clear();
    if (!quiet) {
      fmt::print("{}: {} steps of {:.6g} s ({}), {} DOFs, {}, solver {}, {:.3f} s\n", scene_file, r.steps, r.dt,
                 chosen.steps_automatic ? fmt::format("chosen for accuracy {:g}", r.accuracy ? r.accuracy->target : 0.0)
                                       : std::string("given"),
                 r.dofs, r.integrator, r.solver, r.wall_seconds);
      auto est = [](double e) { return std::isfinite(e) ? fmt::format("{:.2g}", e) : std::string("n/a"); };
      auto extremes = [&est](const ExtremeSet& x, const LinkExtremes& l) {
        return fmt::format("max |v| = {:.6e} m (est. error {}) at point {} (t = {:.6g} s){}", x.max_deflection,
                           est(x.max_deflection_estimated_error), x.max_deflection_point, x.max_deflection_t,
                           l.has_stress ? fmt::format(", max |stress| = {:.6e} Pa (est. error {}) at point {} (t = {:.6g} s)",
                                                      x.max_stress, est(x.max_stress_estimated_error), x.max_stress_point,
                                                      x.max_stress_t)
                                        : "");
      };
      for (const auto& l : r.links)
        if (l.rigid)
          fmt::print("  {:<8} rigid\n", l.name);
        else if (l.has_settled)
          fmt::print("  {:<8} whole run: {}\n  {:<8} settled:   {}\n", l.name, extremes(l, l), "", extremes(l.settled, l));
        else
          fmt::print("  {:<8} {}\n", l.name, extremes(l, l));
      if (r.extremes_after) fmt::print("  settled: the steps from t = {:.6g} s (output.extremes_after)\n", *r.extremes_after);
      fmt::print("  wrote {}\n", dir.string());
      for (const std::string& w : r.warnings)  // those about the input were printed before the run
        if (std::find(before.begin(), before.end(), w) == before.end())
          std::fprintf(stderr, "flexlink: warning: %s\n", printable(w, w.size()).c_str());
    }
    return 0;
  } catch (const Interrupted& e) {
    return report("", e, g_stop_signal == SIGTERM ? 143 : 130);  // 128 + the signal
  } catch (const InputError& e) {
    return report("", e, 2);
  } catch (const KinematicsError& e) {
    return report("", e, 1);
  } catch (const NumericalError& e) {
    return report("", e, 1);
  } catch (const Error& e) {
    return report("", e, 3);
  } catch (const std::filesystem::filesystem_error& e) {  // an output path that vanished or cannot be read
    return report("", e, 3);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "flexlink: out of memory (reduce mass_points or time.steps)\n");
    return 1;
  } catch (const std::exception& e) {
    return report("internal error: ", e, 1);
  }
}

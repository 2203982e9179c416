#pragma once
// The validated scene: everything a run needs, in SI units, with every key of the YAML file
// checked. The mechanism's own keys are read by the mechanism's factory (mechanisms/), which uses
// parse_link() below for the keys every link shares.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/LinkSpec.hpp"
#include "core/SceneReader.hpp"

namespace flexlink {

// Memory caps on a link's mass points, from measured peak memory of whole runs: the load form
// needs about 600 bytes per DOF (banded matrices, factor, state, scratch), the moment form about
// 140 bytes per entry of its dense N x N blocks. The caps keep one link below ~300 MB (load)
// and ~560 MB (moment).
inline constexpr long kMaxMassPointsLoadForm = 500000;
inline constexpr long kMaxMassPointsMomentForm = 2000;

// Reads mechanism.links.<name> with the mechanism-wide material and section as defaults. A link
// with `rigid: true` takes no mass_points and needs material and section only to compute its mass.
// `form` (load | moment) selects the mass-point cap above; form "hermite_fe" reads `elements: k`
// (at most kMaxFiniteElements) instead of mass_points, and the section's area. `extra_keys` are
// further keys the caller reads itself from the link's map (the general linkage's `points`).
// Cap on a finite-element link's elements: 3 DOFs per node, about 1 kB per element in the coupled
// model with its CHOLMOD factor; the cap keeps one link below ~200 MB.
inline constexpr long kMaxFiniteElements = 200000;

LinkSpec parse_link(const SceneNode& mechanism, const std::string& name, const std::string& form = "load",
                    const std::vector<std::string>& extra_keys = {});

struct ModelOptions {
  std::string form = "load";                       // load (production) | moment (seed reference)
  std::string initial_acceleration = "consistent"; // consistent | zero
  bool geometric_stiffness = true;                 // centrifugal and axial-force stiffness
  std::string element = "lumped_fd";               // lumped_fd | hermite_fe (finite-element links)
  std::string mass = "consistent";                 // hermite_fe: consistent | lumped
  std::string crank_root = "clamped";              // hermite_fe: clamped | pinned
};

struct DampingSpec {
  double mass = 0;       // a in C = a M + b K_e, 1/s
  double stiffness = 0;  // b, s
};

struct OutputSpec {
  bool deflection = true, moment = true, stress = true, reactions = true;
  // Written only when output.fields names them: slope, axial force, axial stress, the combined
  // extreme-fibre stresses (two files) and the elastic hinge displacements (hermite_fe).
  bool slope = false, axial = false, axial_stress = false, combined = false, hinges = false;
  std::optional<SceneNode> fields;  // the output.fields node, when given (for errors)
  long every = 1;  // record every k-th step (t = 0 always recorded)
  // output.extremes_after (s; given in seconds or {revolutions: r} of a constant-speed drive): the
  // summary reports the extremes of the steps from then on beside those of the whole run.
  std::optional<double> extremes_after;
  // Column selection, checked against the mechanism by the Recorder: link names, or "link.point"
  // (1-based) columns. Absent: every point of every link.
  std::optional<SceneNode> links, points;
};

// The drive as the analyses need it (typed once, when the scene is read): its law and, for a
// constant-speed crank, the speed from `omega` (rad/s) or `omega_rpm` (rev/min). The mechanism
// reads every key of the drive itself (mechanisms/DriveLaw: make_drive_law), with the same rules;
// a drive whose keys it refuses never reaches an analysis.
struct DriveSpec {
  std::string law = "constant_acceleration";  // constant_acceleration | constant_speed | spin_up | table
  std::optional<double> omega;                // constant_speed: rad/s, when given (omega or omega_rpm)
  bool omega_in_rpm = false;                  // given as omega_rpm
  std::optional<double> theta0_deg;           // when given
  std::optional<SceneNode> node, law_node, omega_node;  // for errors at file:line:col
};

struct Scene {
  std::string file;
  std::string name;  // file stem: default output directory out/<name>/
  SceneNode root;
  SceneNode mechanism;
  std::optional<SceneNode> integrator;  // absent: Newmark average acceleration
  DriveSpec drive;                      // mechanism.drive, typed (the analyses read this)
  ModelOptions model;
  DampingSpec damping;
  double t_end = 0;
  long steps = 0;
  // time.steps (or time.steps_per_revolution) absent or `auto`: steps is 0 after load_scene, and
  // the analysis that runs the scene chooses it for the accuracy target (analyses/RunAccuracy:
  // resolve_steps, choose_run_steps) and sets steps and dt_.
  bool steps_automatic = false;
  // The step t_end / steps, computed once when the scene is read (every analysis uses this value).
  double dt() const { return dt_; }
  double dt_ = 0;  // set by load_scene()
  std::string solver = "auto";
  OutputSpec output;
  // Gravitational acceleration (global x, y; m/s^2), `gravity: [gx, gy]`; none by default. The
  // mechanism carries it into every rigid-body load (Mechanism::set_gravity).
  std::array<double, 2> gravity{0.0, 0.0};
};

// Reads and checks everything but the mechanism's and the integrator's own keys.
Scene load_scene(const std::string& file, const std::vector<std::string>& overrides = {});
// The same checks on a tree already read (scene_tree() in core/SceneReader.hpp); `file` names it.
Scene load_scene(const SceneNode& root, const std::string& file);

}  // namespace flexlink

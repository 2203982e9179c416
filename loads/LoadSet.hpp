#pragma once
// Process loads, springs and dampers of a mechanism (the scene's mechanism.loads and
// mechanism.springs; docs/yaml.md lists the keys, docs/model.md derives how they enter).
//
// A mechanism describes its bodies (links in link order, then sliders, blocks, rigid bodies) and
// its named points (LoadBodies); the scene's loads are resolved against them once (read_load_set).
// At every rigid state the mechanism hands the bodies' motion (BodyMotion) to evaluate(), which
// returns each load as a force (global) and a moment about the body's origin (BodyLoad), split
// into process loads and springs so that the drive torque can be reported in parts, the forces on
// links with their station along the chord (the elastic loads of flexible links), the torques on
// links, and each spring's length, rate, tension and the springs' potential energy.
//
// Every value is a function of the drive angle (a table over the crank angle in degrees, linear,
// periodic in 360 deg), of time (a table in seconds, linear, held constant beyond its ends) or a
// constant.
#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/SceneReader.hpp"

namespace flexlink {

// Rigid motion of a body's frame: a link's chord frame (origin at its start hinge), a slider's or
// a block's (origin at its point, x along its guide), a rigid body's.
struct BodyMotion {
  double theta = 0, omega = 0;                          // frame angle (rad) and its rate (rad/s)
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();     // m, global
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();   // of the origin, m/s
};

// A point of the mechanism: a body and its coordinates in the body's frame (m); body -1 is the
// ground, `local` then the global position.
struct LoadPoint {
  int body = -1;
  Eigen::Vector2d local = Eigen::Vector2d::Zero();
};

// What a mechanism offers to the loads.
struct LoadBodies {
  struct Body {
    std::string name;
    int link = -1;      // its link element (index in link order), -1: not a link
    double length = 0;  // a link's chord length (m)
    bool turns = true;  // a link or a rigid body (a torque acts on it); false: a slider or a block
    // A slider or block on a link's end: that link and the end's station, where the forces on it
    // reach the link's elastic model (a finite-element link's sliding hinge); -1: none.
    int carrier_link = -1;
    double carrier_station = 0;
  };
  std::vector<Body> bodies;
  std::vector<std::pair<std::string, LoadPoint>> points;  // named points, in the order documented per mechanism
};

// A scalar of the drive angle or of time.
class LoadFunction {
 public:
  enum class Kind { constant, angle, time };
  LoadFunction() = default;
  explicit LoadFunction(double value) : value_(value) {}
  // Reads a number, {angle_deg: [...], values: [...]} or {time: [...], values: [...]}.
  static LoadFunction read(const SceneNode& node);

  Kind kind() const { return kind_; }
  bool is_zero() const { return kind_ == Kind::constant && value_ == 0; }
  // At drive angle theta (rad) and time t (s).
  double at(double theta, double t) const;
  std::optional<SceneNode> node;  // where it was read (the refusal of a time table names it)

 private:
  Kind kind_ = Kind::constant;
  double value_ = 0;
  std::vector<double> x_, y_;  // angle (deg) or time (s), strictly increasing; values
};

struct ProcessLoad {
  std::string name;
  LoadPoint at;               // force: its point; torque: at.body is the link or body
  bool torque = false;        // a torque (N m, counter-clockwise positive) instead of a force
  bool body_frame = false;    // force components in the body's frame (frame: link)
  LoadFunction x, y;          // force components (N)
  LoadFunction moment;        // torque (N m)
};

struct SpringDamper {
  std::string name;
  LoadPoint a, b;
  double stiffness = 0;    // N/m
  double free_length = 0;  // m
  double preload = 0;      // N, tension at the free length
  double damping = 0;      // N s/m
};

// A force or moment on a body: force (global, N) through its origin and moment about it (N m).
struct BodyLoad {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  double moment = 0;
};

// A force on a link at a station along its chord (global components): the elastic loads.
struct StationLoad {
  int link = 0;
  double station = 0;  // m from the start hinge, 0..L
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  bool carried = false;  // on a slider or block at the link's end (LinkCoupling::StationForce)
};

struct AppliedLoads {
  std::vector<BodyLoad> loads, springs;  // per body: the process loads' and the springs' parts
  std::vector<StationLoad> stations;     // every force on a link, process loads and springs
  std::vector<double> link_torque;       // per link element: the process torques on it (N m)
  std::vector<double> load_values;      // per process load: its force (x, y; N, global) or torque (N m)
  std::vector<double> spring_length, spring_rate, spring_tension;  // m, m/s, N (tension positive)
  double spring_energy = 0;              // J: sum of 1/2 k (l - l0)^2 + preload (l - l0)
  // Drive torque parts (N m): the rigid inertia and gravity alone, the process loads', the
  // springs' (damping included). Their sum is RigidState::drive_torque.
  double torque_inertia = 0, torque_loads = 0, torque_springs = 0;
  BodyLoad total(std::size_t body) const {
    return {loads[body].force + springs[body].force, loads[body].moment + springs[body].moment};
  }
};

class LoadSet {
 public:
  LoadSet() = default;
  LoadSet(LoadBodies bodies, std::vector<ProcessLoad> loads, std::vector<SpringDamper> springs);

  bool empty() const { return loads_.empty() && springs_.empty(); }
  const std::vector<ProcessLoad>& loads() const { return loads_; }
  const std::vector<SpringDamper>& springs() const { return springs_; }
  const LoadBodies& bodies() const { return bodies_; }
  // The first load with a value given as a table over time (nullptr: none): a load that is not
  // periodic in the crank angle.
  const LoadFunction* time_function() const;

  // The loads at the bodies' motion (one BodyMotion per body of bodies()), drive angle theta (rad)
  // and time t. Throws KinematicsError when a spring's two points coincide (no direction).
  void evaluate(const std::vector<BodyMotion>& motion, double theta, double t, AppliedLoads& out) const;

  // Global position and velocity of a point.
  static Eigen::Vector2d position(const LoadPoint& p, const std::vector<BodyMotion>& motion);
  static Eigen::Vector2d velocity(const LoadPoint& p, const std::vector<BodyMotion>& motion);

 private:
  LoadBodies bodies_;
  int link_count_ = 0;  // 1 + the largest link index of a body (link_torque's size), found once
  std::vector<ProcessLoad> loads_;
  std::vector<SpringDamper> springs_;
};

// Reads mechanism.loads and mechanism.springs (both optional) against the mechanism's bodies and
// points; `start` is the bodies' motion at t = 0 (a spring without free_length takes its length
// there). Every mistake fails at its key (file:line:col).
std::shared_ptr<const LoadSet> read_load_set(const SceneNode& mechanism, const LoadBodies& bodies,
                                             const std::vector<BodyMotion>& start);
// The first table over time among the scene's loads (the node of its `time` key), if any: the
// analyses of a periodic cycle refuse it.
std::optional<SceneNode> time_table(const SceneNode& mechanism);

}  // namespace flexlink

#pragma once
// Rigid kinematics and rigid reactions of a general planar linkage (plain C++, no YAML): bodies
// joined by revolute and prismatic joints, one revolute joint driven. docs/mechanisms.md, chapter
// "Writing a linkage scene", derives every equation below.
//
// Coordinates: every moving body i has q_i = (x_i, y_i, phi_i), the position of its frame origin
// and the frame angle. A link (binary) has its frame on the chord: origin at its first point (the
// start hinge), x towards its second point. A rigid body (three or more joints) has its origin at
// its first point and x towards its second, its joint points fixed in that frame as drawn. A
// block (a slider or a sliding block) is a point mass at its one point; its angle is that of its
// guide.
//
// Constraints Phi(q, t) = 0 (absolute-coordinate formulation, Nikravesh, "Computer-Aided Analysis
// of Mechanical Systems", ch. 3-4):
//   revolute  (a, b) at P:  r_a + R_a p_a - r_b - R_b p_b = 0                    (2 rows)
//   prismatic (g, blk):     n_g . (r_blk - r_g) = 0,  phi_blk - phi_g = 0          (2 rows)
//                           (g = ground: the guide line through two fixed points)
//   drive     (a, b):       phi_b - phi_a - theta(t) = 0                         (1 row)
// Grübler: mobility = 3 n - 2 (revolute + prismatic joints) must be 1, then Phi_q is square.
// Positions: Newton on Phi from the previous solution, continued in crank-angle steps with a
// tangent predictor (the branch never jumps: a step whose corrector moves far from the predictor,
// or across which det Phi_q changes sign, is halved); velocities Phi_q q' = nu, accelerations
// Phi_q q'' = gamma. Reactions: Phi_q^T lambda = D, with D the generalized d'Alembert loads of the
// lumped masses (no gravity, as in every flexlink mechanism); the joint forces are the multipliers.
#include <Eigen/Core>
#include <Eigen/LU>

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "core/Error.hpp"
#include "mechanisms/ConstraintFactor.hpp"
#include "mechanisms/DriveLaw.hpp"

namespace flexlink {

// A named point of the drawing (m, global): a ground pivot, a guide point, or the initial guess of
// a moving joint.
struct LinkagePoint {
  std::string name;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
};

enum class LinkageBodyKind { link, body, block };

struct LinkageBody {
  std::string name;
  LinkageBodyKind kind = LinkageBodyKind::link;
  std::vector<std::string> points;  // link: {start, end}; body: 3 or more; block: {its point}
  double length = 0;                // link: chord length (m); the drawing's points are guesses
  // Rigid inertia in the body frame about its origin: mass (kg), first moment sum m_j p_j (kg m),
  // second (polar) moment sum m_j |p_j|^2 + own inertia (kg m^2).
  double mass = 0;
  Eigen::Vector2d first_moment = Eigen::Vector2d::Zero();
  double second_moment = 0;
  bool flexible = false;  // a link whose elastic model needs its LinkCoupling (links only)
};

enum class LinkageJointKind { revolute, prismatic };

struct LinkageJoint {
  std::string name;
  LinkageJointKind kind = LinkageJointKind::revolute;
  std::string first, second;  // body names, "ground" for the frame. prismatic: first = the guide
                              // (ground or a link / body, along its frame x axis), second = a block
  std::string point;          // revolute: the point where they are joined (both bodies list it)
  std::string guide_from, guide_to;  // prismatic on ground: the guide line's two points
};

// Everything the solver needs. Point, body and joint names are unique; "ground" is reserved.
struct LinkageSpec {
  std::vector<LinkagePoint> points;
  std::vector<LinkageBody> bodies;
  std::vector<LinkageJoint> joints;
  std::string driven_joint;  // a revolute joint: theta = phi_second - phi_first
};

// A mistake in the spec. `item` names the entry ("points.A", "links.crank", "blocks.slider",
// "joints.B", "driven_joint", or "" for the whole linkage) so a reader can point into its file.
class LinkageSpecError : public Error {
 public:
  LinkageSpecError(std::string item, const std::string& message) : Error(message), item_(std::move(item)) {}
  const std::string& item() const { return item_; }

 private:
  std::string item_;
};

// Position, velocity and acceleration of every body at one instant.
struct LinkagePose {
  double t = 0;
  DriveValue drive;
  Eigen::VectorXd q, qd, qdd;  // 3 per moving body: x, y, phi
  // LU of the scaled constraint Jacobian at q (reused by reactions()); set by pose().
  std::shared_ptr<const ConstraintFactor> factor;
};

// Rigid reactions at one instant: the d'Alembert loads of the masses, with their weight under gravity.
struct LinkageReactions {
  Eigen::VectorXd lambda;              // multipliers, in constraint-row order
  std::vector<Eigen::Vector2d> joint;  // per joint: force on `second` by `first` (global, N);
                                       // prismatic: on the block by its guide
  double drive_torque = 0;             // on the driven joint's second body, counter-clockwise (N m)
};

// How the constraint Jacobian is factored (mechanisms/ConstraintFactor): automatic takes the dense
// LU up to kDenseJacobianRows rows (one or two loops: cheapest there) and the sparse KLU above, so a
// chain of L loops costs O(L) per pose.
enum class JacobianKind { automatic, dense, sparse };

// A point of the drawing and where the linkage assembled at the drawing's own crank angle puts it.
struct PointShift {
  std::string name;
  Eigen::Vector2d drawn = Eigen::Vector2d::Zero(), assembled = Eigen::Vector2d::Zero();
  double distance = 0;  // m
};
inline constexpr int kDenseJacobianRows = 24;

class LinkageKinematics {
 public:
  // Checks the topology (names, Grübler mobility = 1, ...) and assembles at t = 0 at the drive's
  // angle from the drawn points (Newton: the branch nearest the drawing). Throws LinkageSpecError for
  // a wrong spec, KinematicsError when the drawing cannot close (residual and joint named).
  LinkageKinematics(LinkageSpec spec, const DriveValue& start, double t_start = 0.0,
                    JacobianKind kind = JacobianKind::automatic);
  // Only checks the topology (names, mobility, ...): for describing a linkage that cannot assemble
  // (`flexlink info`). pose() then throws; assembles_at() and topology_text() work.
  struct Unassembled {};
  LinkageKinematics(LinkageSpec spec, Unassembled);
  bool sparse_jacobian() const { return pattern_ != nullptr; }
  bool assembled() const { return !cache_.empty(); }

  // Whether the loops close at drive angle theta (rad) from the drawing (damped Newton from the
  // drawn points with the driven member turned to theta), away from a toggle (rcond as in pose()).
  // Independent of the continuation cache: the branch nearest the drawing.
  bool assembles_at(double theta) const;
  // Every point of the drawing that a moving body carries, drawn and assembled at the drawing's own
  // crank angle, in the spec's point order (empty for the Unassembled kind). A point far from its
  // drawing means the link lengths do not fit the drawing, often another assembly branch.
  const std::vector<PointShift>& drawing_shifts() const { return shifts_; }
  // The longest member: a link's length or the largest distance between two points of a rigid body.
  double longest_member() const;
  // Every point of the spec (in its order) at the pose: a moving body's points where it carries
  // them, the ground's as drawn.
  std::vector<std::pair<std::string, Eigen::Vector2d>> points_at(const LinkagePose& pose) const;

  const LinkageSpec& spec() const { return spec_; }
  int body_count() const { return static_cast<int>(spec_.bodies.size()); }
  int body_index(const std::string& name) const;  // -1 = ground; throws for an unknown name
  int mobility() const { return mobility_; }
  int loop_count() const { return static_cast<int>(spec_.joints.size()) - body_count(); }
  int rows() const { return rows_; }

  // Pose at the drive value d (t only for messages): positions continued from the nearest solution
  // already found (the branch of the drawing), velocities and accelerations. Throws KinematicsError
  // naming crank angle, t and the loop at a toggle or lock-up, or when Newton does not converge.
  // Thread-safe (the continuation cache is guarded).
  LinkagePose pose(const DriveValue& d, double t) const;

  // Joint forces and drive torque that balance the d'Alembert loads of every body's masses and,
  // with `gravity` (global, m/s^2), their weight.
  // `applied`: further loads on the bodies (3 per body: force x, y (N, global) through its origin and
  // moment about it (N m); process loads, springs), added to the d'Alembert loads.
  LinkageReactions reactions(const LinkagePose& pose, const Eigen::Vector2d& gravity = Eigen::Vector2d::Zero(),
                             const Eigen::VectorXd* applied = nullptr) const;
  // The drive torque (as LinkageReactions::drive_torque) that balances the generalized loads D
  // alone (3 per body, as `applied` above; no inertia).
  double drive_torque_of(const LinkagePose& pose, const Eigen::VectorXd& D) const;
  // The toggle measure of the pose (Mechanism::toggle_measure): det(Js) / prod_j |Js e_j|, the
  // determinant of the scaled constraint Jacobian Js = Dr Phi_q Dc (driving row included) over the
  // product of its column norms (Hadamard's bound), so |g| <= 1; 0 where the joint forces are
  // unbounded (a toggle or lock-up of any loop), of one sign along an assembly branch.
  double toggle_measure(const LinkagePose& pose) const;

  // Global position, velocity and acceleration of a body's local point p at the pose.
  Eigen::Vector2d point(const LinkagePose& s, int body, const Eigen::Vector2d& p) const;
  Eigen::Vector2d point_velocity(const LinkagePose& s, int body, const Eigen::Vector2d& p) const;
  Eigen::Vector2d point_acceleration(const LinkagePose& s, int body, const Eigen::Vector2d& p) const;
  // A body's point by name in its own frame (link: start (0,0), end (L,0)).
  const Eigen::Vector2d& local_point(int body, const std::string& point) const;
  // d'Alembert force (global) and moment about the body's origin of its masses at the pose, with
  // their weight under `gravity`.
  std::pair<Eigen::Vector2d, double> inertia_load(const LinkagePose& s, int body,
                                                  const Eigen::Vector2d& gravity = Eigen::Vector2d::Zero()) const;
  // Constraint residual Phi(q, theta) (m and rad).
  Eigen::VectorXd residual(const Eigen::VectorXd& q, double theta) const;
  // The drive angle the scene's drawing shows (the driven link's drawn angle), rad.
  double drawn_drive_angle() const { return drawn_theta_; }

  // Topology text for `info`: bodies, joints, loops, mobility, and per four-bar loop its Grashof
  // class and (for the loop of the driven link on ground) the crank's angle range if it cannot turn.
  std::string topology_text() const;

 private:
  struct Row {  // where a joint's rows are
    int first = 0, count = 0;
  };
  using Factor = std::shared_ptr<const ConstraintFactor>;
  struct Solved {
    double theta = 0;
    Eigen::VectorXd q;
    Factor lu;            // LU of the scaled Jacobian at q
    double det_sign = 1;  // sign of det Phi_q at q: the assembly branch's indicator
  };
  // LU of the scaled Jacobian Dr Phi_q Dc at q, and the sign of its determinant.
  Factor factor(const Eigen::VectorXd& q, double* det_sign) const;

  void check_topology();
  void jacobian(const Eigen::VectorXd& q, Eigen::MatrixXd& J) const;
  // Every entry of Phi_q at q as emit(row, col, value), in an order and with (row, col) that do
  // not depend on q (the sparse pattern is taken from them once).
  template <class Emit>
  void emit_jacobian(const Eigen::VectorXd& q, Emit&& emit) const;
  // The scaled Jacobian Dr Phi_q Dc, dense (failure messages, toggle measure of the dense kind).
  Eigen::MatrixXd scaled_jacobian(const Eigen::VectorXd& q) const;
  Eigen::VectorXd gamma(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double alpha) const;
  // Newton from q at drive angle theta; returns the iterations used, or -1 when it fails.
  int newton(Eigen::VectorXd& q, double theta, int max_iterations, double* last_residual = nullptr,
             int* worst_row = nullptr) const;
  Solved continue_to(const Solved& from, double theta, double t) const;
  std::string row_owner(int row) const;     // "joint 'B'"
  std::string singular_loop(const Eigen::MatrixXd& J) const;
  std::vector<int> singular_joints(const Eigen::MatrixXd& J) const;
  // "crank O1-A 0.3 m, coupler A-B 0.8 m, ground O2-O1 0.7 m": the members of a loop (the bodies
  // two of its joints join) and their lengths between those joints.
  std::string loop_members(const std::vector<int>& joints) const;
  // The drawn guess drawn_q_ and drawn_theta_, its driven angle on the turn nearest start_theta.
  void set_drawing(double start_theta);
  // drawn_q_ with the driven member turned to drive angle theta.
  Eigen::VectorXd drawing_at(double theta) const;
  [[noreturn]] void fail_motion(const std::string& what, double theta, double t) const;

  LinkageSpec spec_;
  std::vector<std::vector<Eigen::Vector2d>> local_;  // per body: its points in its frame
  std::vector<int> first_body_, second_body_;        // per joint
  std::vector<std::vector<Eigen::Vector2d>> joint_local_;  // per joint: {p_first, p_second}
  std::vector<Row> joint_rows_;
  int drive_joint_ = -1, drive_row_ = 0, rows_ = 0, mobility_ = 0;
  double scale_ = 1;  // characteristic length (m): angles are scaled by it in the Newton norms
  Eigen::VectorXd row_scale_;  // per constraint row: 1 (metres) or scale_ (an angle row)
  Eigen::VectorXd col_scale_;  // per coordinate: 1 (x, y) or 1 / scale_ (phi)
  double drawn_theta_ = 0;
  Eigen::VectorXd drawn_q_;
  std::vector<Eigen::Vector2d> ground_point_;  // per joint on ground: fixed global point
  std::vector<Eigen::Vector2d> guide_dir_;     // per prismatic joint on ground: unit direction

  std::shared_ptr<const SparsePattern> pattern_;  // the sparse kind's pattern, analysed once; null: dense

  mutable std::mutex mutex_;
  mutable std::vector<Solved> cache_;  // solutions found: [0] the start, [1] the latest
  std::vector<PointShift> shifts_;
};

}  // namespace flexlink

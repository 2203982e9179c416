#include "mechanisms/LinkageKinematics.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "core/Geometry.hpp"
#include "mechanisms/FourBar.hpp"  // grashof_class

namespace flexlink {

namespace {
constexpr double kPi = std::numbers::pi;
Eigen::Vector2d rotate(double angle, const Eigen::Vector2d& p) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}
double deg(double rad) { return rad * 180.0 / kPi; }

// Largest crank-angle step of the continuation (rad). Steps are halved when the corrector moves
// far from the predictor or the branch indicator det(Phi_q) changes sign.
constexpr double kMaxStep = 5.0 * kPi / 180.0;
constexpr double kMinStep = 1e-10;
// The largest crank rotation one evaluation continues through (rad): 100 revolutions, 7200 steps
// at most (a few tens of milliseconds), so that an interrupt between evaluations is seen in time.
constexpr double kMaxContinuation = 100 * 2 * kPi;
// Below this reciprocal condition number of the scaled Jacobian the linkage is at a toggle or
// lock-up: the joint forces grow as 1/rcond (the dedicated classes stop at sin = 1e-6 of the
// toggle angle; rcond is of that order there).
constexpr double kToggleRcond = 1e-7;
constexpr int kNewtonIterations = 12;
constexpr int kAssemblyIterations = 100;

const char* kind_word(LinkageBodyKind k) {
  return k == LinkageBodyKind::link ? "links" : k == LinkageBodyKind::body ? "links" : "blocks";
}
}  // namespace

// ----------------------------------------------------------------------------------------------
// Topology

int LinkageKinematics::body_index(const std::string& name) const {
  if (name == "ground") return -1;
  for (int i = 0; i < body_count(); ++i)
    if (spec_.bodies[i].name == name) return i;
  throw LinkageSpecError("", "unknown body '" + name + "'");
}

LinkageKinematics::LinkageKinematics(LinkageSpec spec, Unassembled) : spec_(std::move(spec)) {
  check_topology();
  set_drawing(0.0);
}

LinkageKinematics::LinkageKinematics(LinkageSpec spec, const DriveValue& start, double t_start, JacobianKind kind)
    : spec_(std::move(spec)) {
  check_topology();
  if (kind == JacobianKind::sparse || (kind == JacobianKind::automatic && rows_ > kDenseJacobianRows)) {
    std::vector<int> row, col;
    std::vector<double> scale;
    emit_jacobian(Eigen::VectorXd::Zero(3 * body_count()), [&](int r, int c, double) {
      row.push_back(r), col.push_back(c), scale.push_back(row_scale_[r] * col_scale_[c]);
    });
    pattern_ = std::make_shared<const SparsePattern>(rows_, row, col, scale);
  }
  set_drawing(start.theta);

  // Close the drawing at its own drive angle (damped Newton), then continue to the start angle.
  Solved drawn;
  drawn.theta = drawn_theta_;
  drawn.q = drawn_q_;
  double res = 0;
  int row = 0;
  if (newton(drawn.q, drawn_theta_, kAssemblyIterations, &res, &row) < 0) {
    // Where Newton stalls the loop that cannot close is stretched to its limit: the left null
    // vector of the Jacobian there loads its joints (as at a toggle), and its members are named
    // with their lengths. The largest residual row may be in another loop.
    std::string loop;
    if (drawn.q.allFinite()) {
      const std::vector<int> joints = singular_joints(scaled_jacobian(drawn.q));
      std::vector<std::string> names;
      for (int j : joints) names.push_back(spec_.joints[j].name);
      loop = fmt::format("the loop through joints {} does not close with its members' lengths ({}); ",
                         fmt::join(names, ", "), loop_members(joints));
    }
    throw KinematicsError(fmt::format(
        "the linkage cannot assemble as drawn (crank angle {:.6g} deg, t = {:.6g} s): {}the loop-closure residual "
        "stays at {} after {} Newton iterations (largest at {}); check the link lengths and the points{}",
        deg(drawn_theta_), t_start, loop,
        std::isfinite(res) ? fmt::format("{:.3g} m", res) : std::string("a value that is not finite"),
        kAssemblyIterations, row_owner(row),
        std::isfinite(res) ? "" : " (coordinates too large for the loop equations: are they in metres?)"));
  }
  auto singular_drawing = [this](const Eigen::VectorXd& q, double t) {
    // The smallest singular value's vectors: the left one loads the dependent joints (a self-stress:
    // they over-constrain their members), the right one moves bodies with the crank held (a free
    // motion). Both exist together in a square Jacobian; at a toggle they are the locked loop's.
    const Eigen::MatrixXd Js = scaled_jacobian(q);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeFullV);
    const Eigen::VectorXd v = svd.matrixV().col(Js.cols() - 1);
    std::vector<std::string> joints, bodies;
    for (int j : singular_joints(Js)) joints.push_back(spec_.joints[j].name);
    const double top = v.cwiseAbs().maxCoeff();
    for (int i = 0; i < body_count(); ++i)
      if (v.segment<3>(3 * i).cwiseAbs().maxCoeff() > 1e-3 * top) bodies.push_back(spec_.bodies[i].name);
    const double sigma = svd.singularValues().size() ? svd.singularValues().tail(1)[0] : 0.0;
    return fmt::format(
        "the linkage is singular as drawn (crank angle {:.6g} deg, t = {:.6g} s): its constraint equations are "
        "dependent (smallest singular value {:.3g} of the scaled Jacobian), so the Gruebler count (mobility {}) does not "
        "describe it: joints {} over-constrain their members, and {} {} can move with the crank held; the drawing is at a "
        "toggle position, or joints are redundant and bodies free (remove a redundant joint, guide or join the free "
        "bodies)",
        deg(drawn_theta_), t, sigma, mobility_, fmt::join(joints, ", "), bodies.size() == 1 ? "body" : "bodies",
        fmt::join(bodies, ", "));
  };
  drawn.lu = factor(drawn.q, &drawn.det_sign);
  if (!(drawn.lu->rcond() >= kToggleRcond)) throw KinematicsError(singular_drawing(drawn.q, t_start));
  cache_.push_back(drawn);
  // How far the assembly moved each point of the drawing (drawing_shifts()).
  {
    LinkagePose at_drawing;
    at_drawing.q = drawn.q;
    std::map<std::string, Eigen::Vector2d> drawn_at;
    for (const auto& p : spec_.points) drawn_at[p.name] = p.at;
    for (const auto& [name, where] : points_at(at_drawing)) {
      bool moving = false;
      for (const auto& b : spec_.bodies) moving = moving || std::find(b.points.begin(), b.points.end(), name) != b.points.end();
      if (moving) shifts_.push_back({name, drawn_at[name], where, (where - drawn_at[name]).norm()});
    }
  }
  // The start pose: checks the start angle can be reached on the drawn branch without a toggle.
  (void)pose(start, t_start);
  cache_[0] = cache_.back();
}

void LinkageKinematics::set_drawing(double start_theta) {
  // Drawn configuration: the Newton guess that picks the assembly branch.
  const int n = body_count();
  drawn_q_.resize(3 * n);
  std::map<std::string, Eigen::Vector2d> at;
  for (const auto& p : spec_.points) at[p.name] = p.at;
  for (int i = 0; i < n; ++i) {
    const LinkageBody& b = spec_.bodies[i];
    const Eigen::Vector2d o = at[b.points[0]];
    double phi = 0;
    if (b.kind != LinkageBodyKind::block) {
      const Eigen::Vector2d d = at[b.points[1]] - o;
      phi = std::atan2(d.y(), d.x());
    }
    drawn_q_.segment<3>(3 * i) << o.x(), o.y(), phi;
  }
  // A block's angle is its guide's.
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    if (spec_.joints[j].kind != LinkageJointKind::prismatic) continue;
    const int g = first_body_[j], blk = second_body_[j];
    drawn_q_[3 * blk + 2] = g < 0 ? std::atan2(guide_dir_[j].y(), guide_dir_[j].x()) : drawn_q_[3 * g + 2];
  }
  const int a = first_body_[drive_joint_], b = second_body_[drive_joint_];
  auto drive_angle = [&](const Eigen::VectorXd& q) { return (b < 0 ? 0.0 : q[3 * b + 2]) - (a < 0 ? 0.0 : q[3 * a + 2]); };
  // Take the drawn driven angle to the turn nearest the drive's start angle.
  const double turns = std::round((start_theta - drive_angle(drawn_q_)) / (2 * kPi));
  if (b >= 0) drawn_q_[3 * b + 2] += 2 * kPi * turns;
  else drawn_q_[3 * a + 2] -= 2 * kPi * turns;  // ground listed second: theta = -phi_first
  drawn_theta_ = drive_angle(drawn_q_);
}

Eigen::VectorXd LinkageKinematics::drawing_at(double theta) const {
  // Turn the driven member about the driven joint by theta - drawn_theta_ (its frame origin moves
  // with it when the joint is not at its origin).
  Eigen::VectorXd q = drawn_q_;
  const int a = first_body_[drive_joint_], b = second_body_[drive_joint_];
  const int moved = b >= 0 ? b : a;
  const double turn = b >= 0 ? theta - drawn_theta_ : -(theta - drawn_theta_);
  const Eigen::Vector2d pivot = ground_point_[drive_joint_];
  const int side = b >= 0 ? 1 : 0;
  const Eigen::Vector2d joint_at = q.segment<2>(3 * moved) + rotate(q[3 * moved + 2], joint_local_[drive_joint_][side]);
  const Eigen::Vector2d centre = (a < 0 || b < 0) ? pivot : joint_at;
  q.segment<2>(3 * moved) = centre + rotate(turn, q.segment<2>(3 * moved) - centre);
  q[3 * moved + 2] += turn;
  return q;
}

bool LinkageKinematics::assembles_at(double theta) const {
  if (!std::isfinite(theta)) return false;
  Eigen::VectorXd q = drawing_at(theta);
  if (newton(q, theta, kAssemblyIterations) < 0 || !q.allFinite()) return false;
  double sign = 0;
  const double rc = factor(q, &sign)->rcond();
  return rc >= kToggleRcond;
}

double LinkageKinematics::longest_member() const {
  double longest = 0;
  for (int i = 0; i < body_count(); ++i)
    for (std::size_t p = 0; p < local_[i].size(); ++p)
      for (std::size_t r = p + 1; r < local_[i].size(); ++r) longest = std::max(longest, (local_[i][p] - local_[i][r]).norm());
  return longest;
}

std::vector<std::pair<std::string, Eigen::Vector2d>> LinkageKinematics::points_at(const LinkagePose& pose) const {
  std::vector<std::pair<std::string, Eigen::Vector2d>> out;
  for (const LinkagePoint& p : spec_.points) {
    Eigen::Vector2d where = p.at;
    for (int i = 0; i < body_count(); ++i) {
      const auto& pts = spec_.bodies[i].points;
      const auto it = std::find(pts.begin(), pts.end(), p.name);
      if (it == pts.end()) continue;
      where = point(pose, i, local_[i][it - pts.begin()]);
      break;
    }
    out.emplace_back(p.name, where);
  }
  return out;
}

void LinkageKinematics::check_topology() {
  std::map<std::string, Eigen::Vector2d> at;
  for (const auto& p : spec_.points) {
    if (p.name == "ground") throw LinkageSpecError("points." + p.name, "'ground' names the frame, not a point");
    if (!at.emplace(p.name, p.at).second) throw LinkageSpecError("points." + p.name, "duplicate point");
    if (!p.at.allFinite()) throw LinkageSpecError("points." + p.name, "coordinates must be finite");
  }
  std::set<std::string> names;
  scale_ = 0;
  for (const auto& b : spec_.bodies) {
    const std::string item = std::string(kind_word(b.kind)) + "." + b.name;
    if (b.name == "ground") throw LinkageSpecError(item, "'ground' names the frame: choose another name");
    if (!names.insert(b.name).second) throw LinkageSpecError(item, "a link or block of this name exists already");
    const std::size_t want = b.kind == LinkageBodyKind::link ? 2 : b.kind == LinkageBodyKind::block ? 1 : 3;
    if (b.kind == LinkageBodyKind::body ? b.points.size() < want : b.points.size() != want)
      throw LinkageSpecError(item, fmt::format("a {} has {} point{}, found {}",
                                               b.kind == LinkageBodyKind::link    ? "link"
                                               : b.kind == LinkageBodyKind::block ? "block"
                                                                                  : "rigid body",
                                               b.kind == LinkageBodyKind::body ? "3 or more" : std::to_string(want),
                                               want == 1 ? "" : "s", b.points.size()));
    std::set<std::string> own;
    for (const auto& p : b.points) {
      if (!at.count(p)) {
        std::vector<std::string> cands;
        for (const auto& q : spec_.points) cands.push_back(q.name);
        const std::string near = closest_match(p, cands);
        throw LinkageSpecError(item, "unknown point '" + p + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
      if (!own.insert(p).second) throw LinkageSpecError(item, "lists point '" + p + "' twice");
    }
    if (b.kind == LinkageBodyKind::link && !(b.length > 0)) throw LinkageSpecError(item, "length must be positive");
    if (!(b.mass >= 0) || !std::isfinite(b.mass)) throw LinkageSpecError(item, "mass must not be negative");
    scale_ = std::max(scale_, b.length);
  }
  // Local points.
  const int n = body_count();
  local_.assign(n, {});
  for (int i = 0; i < n; ++i) {
    const LinkageBody& b = spec_.bodies[i];
    if (b.kind == LinkageBodyKind::link) {
      local_[i] = {Eigen::Vector2d::Zero(), Eigen::Vector2d(b.length, 0)};
    } else if (b.kind == LinkageBodyKind::block) {
      local_[i] = {Eigen::Vector2d::Zero()};
    } else {
      const Eigen::Vector2d o = at[b.points[0]], x = at[b.points[1]] - o;
      if (!(x.norm() > 0))
        throw LinkageSpecError("links." + b.name, "its first two points coincide: they define its frame");
      const double phi = std::atan2(x.y(), x.x());
      for (const auto& p : b.points) {
        local_[i].push_back(rotate(-phi, at[p] - o));
        scale_ = std::max(scale_, local_[i].back().norm());
      }
    }
  }
  for (const auto& p : spec_.points) scale_ = std::max(scale_, p.at.norm());
  if (!(scale_ > 0)) scale_ = 1;

  // Joints.
  const int nj = static_cast<int>(spec_.joints.size());
  first_body_.assign(nj, -1), second_body_.assign(nj, -1);
  joint_local_.assign(nj, {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()});
  ground_point_.assign(nj, Eigen::Vector2d::Zero());
  guide_dir_.assign(nj, Eigen::Vector2d::Zero());
  joint_rows_.assign(nj, {});
  std::vector<int> joints_of(n, 0);
  std::set<std::string> joint_names;
  int revolute = 0, prismatic = 0;
  auto find_body = [&](const std::string& name, const std::string& item) {
    if (name == "ground") return -1;
    for (int i = 0; i < n; ++i)
      if (spec_.bodies[i].name == name) return i;
    std::vector<std::string> cands{"ground"};
    for (const auto& b : spec_.bodies) cands.push_back(b.name);
    const std::string near = closest_match(name, cands);
    throw LinkageSpecError(item, "unknown link or block '" + name + "'" +
                                     (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  };
  auto local_of = [&](int body, const std::string& point, const std::string& item) -> Eigen::Vector2d {
    const auto& pts = spec_.bodies[body].points;
    const auto it = std::find(pts.begin(), pts.end(), point);
    if (it == pts.end())
      throw LinkageSpecError(item, fmt::format("'{}' has no point '{}' (its points: {})", spec_.bodies[body].name,
                                               point, fmt::join(pts, ", ")));
    return local_[body][it - pts.begin()];
  };
  rows_ = 0;
  for (int j = 0; j < nj; ++j) {
    const LinkageJoint& jt = spec_.joints[j];
    const std::string item = "joints." + jt.name;
    if (!joint_names.insert(jt.name).second) throw LinkageSpecError(item, "duplicate joint name");
    const int a = find_body(jt.first, item), b = find_body(jt.second, item);
    if (a == b) throw LinkageSpecError(item, "joins '" + jt.first + "' to itself");
    first_body_[j] = a, second_body_[j] = b;
    for (int k = 0; k < j; ++k) {
      const LinkageJoint& o = spec_.joints[k];
      const bool same_pair = (first_body_[k] == a && second_body_[k] == b) || (first_body_[k] == b && second_body_[k] == a);
      if (same_pair && o.kind == jt.kind && (jt.kind == LinkageJointKind::prismatic || o.point == jt.point))
        throw LinkageSpecError(item, fmt::format("duplicate joint: '{}' already joins '{}' and '{}'{}", o.name,
                                                 o.first, o.second,
                                                 jt.kind == LinkageJointKind::revolute ? " at '" + jt.point + "'" : ""));
    }
    if (jt.kind == LinkageJointKind::revolute) {
      ++revolute;
      if (!at.count(jt.point)) throw LinkageSpecError(item, "unknown point '" + jt.point + "'");
      if (a >= 0) joint_local_[j][0] = local_of(a, jt.point, item);
      if (b >= 0) joint_local_[j][1] = local_of(b, jt.point, item);
      ground_point_[j] = at[jt.point];
    } else {
      ++prismatic;
      if (b < 0 || spec_.bodies[b].kind != LinkageBodyKind::block)
        throw LinkageSpecError(item, "a prismatic joint's second member must be a block (a slider or sliding block)");
      if (a >= 0 && spec_.bodies[a].kind == LinkageBodyKind::block)
        throw LinkageSpecError(item, "a block cannot guide another block: guide it on ground or on a link");
      if (a < 0) {
        if (!at.count(jt.guide_from) || !at.count(jt.guide_to))
          throw LinkageSpecError(item, "unknown guide point '" + (at.count(jt.guide_from) ? jt.guide_to : jt.guide_from) + "'");
        const Eigen::Vector2d d = at[jt.guide_to] - at[jt.guide_from];
        if (!(d.norm() > 1e-12 * scale_))
          throw LinkageSpecError(item, fmt::format("the guide line from '{}' to '{}' has zero length: it has no direction",
                                                   jt.guide_from, jt.guide_to));
        guide_dir_[j] = d.normalized();
        ground_point_[j] = at[jt.guide_from];
      }
    }
    if (a >= 0) ++joints_of[a];
    if (b >= 0) ++joints_of[b];
    joint_rows_[j] = {rows_, 2};
    rows_ += 2;
  }
  for (int i = 0; i < n; ++i)
    if (joints_of[i] == 0)
      throw LinkageSpecError(std::string(kind_word(spec_.bodies[i].kind)) + "." + spec_.bodies[i].name,
                             "is not joined to anything: no joint names it");
  // Every body must reach the ground through joints.
  {
    std::vector<bool> reached(n, false);
    for (bool grew = true; grew;) {
      grew = false;
      for (int j = 0; j < nj; ++j) {
        const int a = first_body_[j], b = second_body_[j];
        const bool ra = a < 0 || reached[a], rb = b < 0 || reached[b];
        if (ra && !rb) reached[b] = grew = true;
        if (rb && !ra) reached[a] = grew = true;
      }
    }
    for (int i = 0; i < n; ++i)
      if (!reached[i])
        throw LinkageSpecError(std::string(kind_word(spec_.bodies[i].kind)) + "." + spec_.bodies[i].name,
                               "is not connected to the ground through any chain of joints");
  }
  mobility_ = 3 * n - 2 * (revolute + prismatic);
  if (mobility_ != 1)
    throw LinkageSpecError(
        "", fmt::format("mobility {} (Gruebler: 3 x {} moving bodies - 2 x {} joints ({} revolute, {} prismatic)); "
                        "a linkage with one driven joint needs mobility 1{}",
                        mobility_, n, revolute + prismatic, revolute, prismatic,
                        mobility_ < 1 ? ": it is a structure or over-constrained" : ": add joints or remove bodies"));
  drive_joint_ = -1;
  for (int j = 0; j < nj; ++j)
    if (spec_.joints[j].name == spec_.driven_joint) drive_joint_ = j;
  if (drive_joint_ < 0) {
    std::vector<std::string> cands;
    for (const auto& jt : spec_.joints) cands.push_back(jt.name);
    const std::string near = closest_match(spec_.driven_joint, cands);
    throw LinkageSpecError("driven_joint", "no joint named '" + spec_.driven_joint + "'" +
                                               (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
  if (spec_.joints[drive_joint_].kind != LinkageJointKind::revolute)
    throw LinkageSpecError("driven_joint", "the driven joint must be revolute (a crank)");
  drive_row_ = rows_;
  rows_ += 1;
  // A flexible link carries the drive torque only at its start (its bending moment M(0) = -T), and
  // at most one sliding block (LinkCoupling has one point load).
  const LinkageJoint& dj = spec_.joints[drive_joint_];
  for (int side = 0; side < 2; ++side) {
    const int body = side == 0 ? first_body_[drive_joint_] : second_body_[drive_joint_];
    if (body >= 0 && spec_.bodies[body].flexible && spec_.bodies[body].points[0] != dj.point)
      throw LinkageSpecError("driven_joint", fmt::format("the driven joint '{}' is at the end of the flexible link '{}': "
                                                         "list '{}' first in its points (the drive torque enters at the start)",
                                                         dj.name, spec_.bodies[body].name, dj.point));
  }
  row_scale_ = Eigen::VectorXd::Ones(rows_);
  row_scale_[drive_row_] = scale_;
  for (int j = 0; j < nj; ++j)
    if (spec_.joints[j].kind == LinkageJointKind::prismatic) row_scale_[joint_rows_[j].first + 1] = scale_;
  col_scale_ = Eigen::VectorXd::Ones(3 * n);
  for (int i = 0; i < n; ++i) col_scale_[3 * i + 2] = 1 / scale_;
  std::vector<int> blocks_on(n, 0);
  for (int j = 0; j < nj; ++j)
    if (spec_.joints[j].kind == LinkageJointKind::prismatic && first_body_[j] >= 0 &&
        spec_.bodies[first_body_[j]].flexible && ++blocks_on[first_body_[j]] > 1)
      throw LinkageSpecError("joints." + spec_.joints[j].name,
                             "a flexible link carries at most one sliding block; make the link rigid or move the block");
}

// ----------------------------------------------------------------------------------------------
// Constraints

Eigen::VectorXd LinkageKinematics::residual(const Eigen::VectorXd& q, double theta) const {
  Eigen::VectorXd phi(rows_);
  auto pos = [&](int body, const Eigen::Vector2d& p) -> Eigen::Vector2d {
    return q.segment<2>(3 * body) + rotate(q[3 * body + 2], p);
  };
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    const int a = first_body_[j], b = second_body_[j], r = joint_rows_[j].first;
    if (spec_.joints[j].kind == LinkageJointKind::revolute) {
      const Eigen::Vector2d pa = a < 0 ? ground_point_[j] : pos(a, joint_local_[j][0]);
      const Eigen::Vector2d pb = b < 0 ? ground_point_[j] : pos(b, joint_local_[j][1]);
      phi.segment<2>(r) = pa - pb;
    } else if (a < 0) {
      phi[r] = perp(guide_dir_[j]).dot(q.segment<2>(3 * b) - ground_point_[j]);
      phi[r + 1] = q[3 * b + 2] - std::atan2(guide_dir_[j].y(), guide_dir_[j].x());
    } else {
      phi[r] = perp(unit(q[3 * a + 2])).dot(q.segment<2>(3 * b) - q.segment<2>(3 * a));
      phi[r + 1] = q[3 * b + 2] - q[3 * a + 2];
    }
  }
  const int a = first_body_[drive_joint_], b = second_body_[drive_joint_];
  phi[drive_row_] = (b < 0 ? 0.0 : q[3 * b + 2]) - (a < 0 ? 0.0 : q[3 * a + 2]) - theta;
  return phi;
}

template <class Emit>
void LinkageKinematics::emit_jacobian(const Eigen::VectorXd& q, Emit&& emit) const {
  auto block = [&](int r, int c, const Eigen::Matrix2d& m) {
    emit(r, c, m(0, 0)), emit(r + 1, c, m(1, 0)), emit(r, c + 1, m(0, 1)), emit(r + 1, c + 1, m(1, 1));
  };
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    const int a = first_body_[j], b = second_body_[j], r = joint_rows_[j].first;
    if (spec_.joints[j].kind == LinkageJointKind::revolute) {
      if (a >= 0) {
        block(r, 3 * a, Eigen::Matrix2d::Identity());
        const Eigen::Vector2d v = perp(rotate(q[3 * a + 2], joint_local_[j][0]));
        emit(r, 3 * a + 2, v.x()), emit(r + 1, 3 * a + 2, v.y());
      }
      if (b >= 0) {
        block(r, 3 * b, -Eigen::Matrix2d::Identity());
        const Eigen::Vector2d v = -perp(rotate(q[3 * b + 2], joint_local_[j][1]));
        emit(r, 3 * b + 2, v.x()), emit(r + 1, 3 * b + 2, v.y());
      }
    } else if (a < 0) {
      const Eigen::Vector2d nrm = perp(guide_dir_[j]);
      emit(r, 3 * b, nrm.x()), emit(r, 3 * b + 1, nrm.y());
      emit(r + 1, 3 * b + 2, 1.0);
    } else {
      const Eigen::Vector2d u = unit(q[3 * a + 2]), nrm = perp(u);
      const Eigen::Vector2d d = q.segment<2>(3 * b) - q.segment<2>(3 * a);
      emit(r, 3 * b, nrm.x()), emit(r, 3 * b + 1, nrm.y());
      emit(r, 3 * a, -nrm.x()), emit(r, 3 * a + 1, -nrm.y());
      emit(r, 3 * a + 2, -u.dot(d));
      emit(r + 1, 3 * b + 2, 1.0);
      emit(r + 1, 3 * a + 2, -1.0);
    }
  }
  const int a = first_body_[drive_joint_], b = second_body_[drive_joint_];
  if (b >= 0) emit(drive_row_, 3 * b + 2, 1.0);
  if (a >= 0) emit(drive_row_, 3 * a + 2, -1.0);
}

void LinkageKinematics::jacobian(const Eigen::VectorXd& q, Eigen::MatrixXd& J) const {
  J.setZero(rows_, 3 * body_count());
  emit_jacobian(q, [&](int r, int c, double v) { J(r, c) = v; });
}

Eigen::MatrixXd LinkageKinematics::scaled_jacobian(const Eigen::VectorXd& q) const {
  Eigen::MatrixXd J;
  jacobian(q, J);
  return row_scale_.asDiagonal() * J * col_scale_.asDiagonal();
}

Eigen::VectorXd LinkageKinematics::gamma(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double alpha) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(rows_);
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    const int a = first_body_[j], b = second_body_[j], r = joint_rows_[j].first;
    if (spec_.joints[j].kind == LinkageJointKind::revolute) {
      // d2/dt2 of r + R p: r'' + alpha k x (R p) - omega^2 R p.
      if (a >= 0) g.segment<2>(r) += qd[3 * a + 2] * qd[3 * a + 2] * rotate(q[3 * a + 2], joint_local_[j][0]);
      if (b >= 0) g.segment<2>(r) -= qd[3 * b + 2] * qd[3 * b + 2] * rotate(q[3 * b + 2], joint_local_[j][1]);
    } else if (a >= 0) {
      // n . d: (n . d)'' = n . d'' - alpha u . d - 2 omega u . d' - omega^2 n . d.
      const double w = qd[3 * a + 2];
      const Eigen::Vector2d u = unit(q[3 * a + 2]), nrm = perp(u);
      const Eigen::Vector2d d = q.segment<2>(3 * b) - q.segment<2>(3 * a);
      const Eigen::Vector2d dd = qd.segment<2>(3 * b) - qd.segment<2>(3 * a);
      g[r] = 2 * w * u.dot(dd) + w * w * nrm.dot(d);
    }
  }
  g[drive_row_] = alpha;
  return g;
}

std::string LinkageKinematics::row_owner(int row) const {
  if (row == drive_row_) return fmt::format("the drive of joint '{}'", spec_.driven_joint);
  for (std::size_t j = 0; j < spec_.joints.size(); ++j)
    if (row >= joint_rows_[j].first && row < joint_rows_[j].first + joint_rows_[j].count)
      return "joint '" + spec_.joints[j].name + "'";
  return "?";
}

int LinkageKinematics::newton(Eigen::VectorXd& q, double theta, int max_iterations, double* last_residual,
                              int* worst_row) const {
  // Residual norm with angle rows in metres (times the linkage's size).
  auto norm = [&](const Eigen::VectorXd& phi, int* where) {
    double worst = -1;
    for (int k = 0; k < rows_; ++k) {
      const double v = std::abs(phi[k]) * row_scale_[k];
      if (!(v <= worst)) worst = v, *where = k;  // NaN counts as worst
    }
    return worst;
  };
  const double tol = 1e-14 * scale_;
  const bool damped = max_iterations > kNewtonIterations;
  Eigen::MatrixXd J;
  Eigen::VectorXd phi = residual(q, theta);
  int where = 0;
  double r = norm(phi, &where), previous = HUGE_VAL;
  for (int it = 0;; ++it) {
    if (last_residual) *last_residual = r;
    if (worst_row) *worst_row = where;
    // Converged, or at the round-off floor (no progress, already tiny).
    if (r <= tol || (r <= 1e-10 * scale_ && r > 0.5 * previous)) return it;
    if (it == max_iterations || !std::isfinite(r)) return -1;
    Eigen::VectorXd dq;
    if (pattern_) {  // Js dy = -Dr phi, dq = Dc dy
      double sign = 0;
      dq = col_scale_.cwiseProduct(factor(q, &sign)->solve(-row_scale_.cwiseProduct(phi)));
    } else {
      jacobian(q, J);
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(J);
      dq = lu.solve(-phi);
    }
    if (!dq.allFinite()) return -1;
    double step = 1;
    Eigen::VectorXd trial = q + dq;
    Eigen::VectorXd phi_trial = residual(trial, theta);
    int w = 0;
    double r_trial = norm(phi_trial, &w);
    while (damped && !(r_trial < r) && step > 1e-4) {  // backtracking for a rough drawing
      step *= 0.5;
      trial = q + step * dq;
      phi_trial = residual(trial, theta);
      r_trial = norm(phi_trial, &w);
    }
    previous = r;
    q = trial, phi = phi_trial, r = r_trial, where = w;
  }
}

// ----------------------------------------------------------------------------------------------
// Motion

std::vector<int> LinkageKinematics::singular_joints(const Eigen::MatrixXd& J) const {
  // The left singular vector of the smallest singular value is a self-stress of the linkage: the
  // joints it loads form the loop that locks.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullU);
  const Eigen::VectorXd u = svd.matrixU().col(J.rows() - 1);
  std::vector<int> out;
  const double top = u.cwiseAbs().maxCoeff();
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    const auto [first, count] = joint_rows_[j];
    if (u.segment(first, count).cwiseAbs().maxCoeff() > 1e-3 * top) out.push_back(static_cast<int>(j));
  }
  return out;
}

std::string LinkageKinematics::singular_loop(const Eigen::MatrixXd& J) const {
  std::vector<std::string> names;
  for (int j : singular_joints(J)) names.push_back(spec_.joints[j].name);
  return fmt::format("the loop through joints {}", fmt::join(names, ", "));
}

std::string LinkageKinematics::loop_members(const std::vector<int>& joints) const {
  // Every member (ground included) two or more of the joints join, with its length between the
  // points of its first two (a prismatic joint has no point: its member is named without a length).
  std::vector<std::string> out;
  for (int body = -1; body < body_count(); ++body) {
    std::vector<int> at;
    for (int j : joints)
      if (first_body_[j] == body || second_body_[j] == body) at.push_back(j);
    if (at.size() < 2) continue;
    const std::string name = body < 0 ? std::string("ground") : spec_.bodies[body].name;
    const LinkageJoint &j1 = spec_.joints[at[0]], &j2 = spec_.joints[at[1]];
    if (j1.kind != LinkageJointKind::revolute || j2.kind != LinkageJointKind::revolute) {
      out.push_back(name);
      continue;
    }
    auto local = [&](int j) {
      return body < 0 ? ground_point_[j] : joint_local_[j][first_body_[j] == body ? 0 : 1];
    };
    out.push_back(fmt::format("{} {}-{} {:.6g} m", name, j1.point, j2.point, (local(at[0]) - local(at[1])).norm()));
  }
  return fmt::format("{}", fmt::join(out, ", "));
}

void LinkageKinematics::fail_motion(const std::string& what, double theta, double t) const {
  throw KinematicsError(fmt::format("{} at crank angle {:.6g} deg (t = {:.6g} s)", what, deg(theta), t));
}

LinkageKinematics::Factor LinkageKinematics::factor(const Eigen::VectorXd& q, double* det_sign) const {
  Factor lu;
  if (pattern_) {
    thread_local std::vector<double> values;
    values.clear();
    emit_jacobian(q, [&](int, int, double v) { values.push_back(v); });
    lu = pattern_->factor(values.data());
  } else {
    lu = dense_constraint_factor(scaled_jacobian(q));
  }
  *det_sign = lu->det_sign();
  return lu;
}

LinkageKinematics::Solved LinkageKinematics::continue_to(const Solved& from, double theta, double t) const {
  // Bounded work per evaluation: a crank that turns thousands of revolutions between two
  // evaluated instants (omega0: 1e8 at a millisecond step) would take minutes of 5 deg steps, and
  // no time step resolves such a motion anyway.
  if (!(std::abs(theta - from.theta) <= kMaxContinuation))
    throw KinematicsError(fmt::format(
        "the crank turns {:.4g} revolutions between two evaluated instants (from {:.6g} deg to {:.6g} deg, t = "
        "{:.6g} s), more than the {:.0f} the linkage's continuation follows at once: no time step resolves such a "
        "motion; reduce the crank speed or the time step",
        std::abs(theta - from.theta) / (2 * kPi), deg(from.theta), deg(theta), t, kMaxContinuation / (2 * kPi)));
  Solved cur = from;
  double step = kMaxStep;
  Eigen::VectorXd drive_unit = Eigen::VectorXd::Zero(rows_);
  drive_unit[drive_row_] = row_scale_[drive_row_];  // Dr e_drive
  auto scaled = [&](const Eigen::VectorXd& v) {  // largest coordinate change, angles in metres
    double s = 0;
    for (int i = 0; i < body_count(); ++i)
      s = std::max({s, std::abs(v[3 * i]), std::abs(v[3 * i + 1]), scale_ * std::abs(v[3 * i + 2])});
    return s;
  };
  // Chord (simplified Newton) iterations with a given scaled factor; true when q converged.
  auto chord = [&](Eigen::VectorXd& q, double th, const ConstraintFactor& lu) {
    const double tol = 1e-14 * scale_;
    Eigen::VectorXd trial = q;
    double previous = HUGE_VAL;
    for (int it = 0; it < 4; ++it) {
      const Eigen::VectorXd phi = residual(trial, th);
      const double r = row_scale_.cwiseProduct(phi).cwiseAbs().maxCoeff();
      if (r <= tol) {
        q = trial;
        return true;
      }
      if (!(r < 0.5 * previous)) return false;  // not contracting (or NaN)
      previous = r;
      trial += col_scale_.cwiseProduct(lu.solve(-row_scale_.cwiseProduct(phi)));  // Js dy = -Dr phi
    }
    return false;
  };
  int its = 0;
  while (cur.theta != theta) {
    const double remaining = theta - cur.theta;
    const double h = std::abs(remaining) <= step ? remaining : std::copysign(step, remaining);
    // Tangent predictor with the factor at the current solution: dq/dtheta = Phi_q^-1 e_drive,
    // d2q/dtheta2 = Phi_q^-1 gamma(q, dq/dtheta, 0).
    const Eigen::VectorXd dq = col_scale_.cwiseProduct(cur.lu->solve(drive_unit));
    const Eigen::VectorXd ddq = col_scale_.cwiseProduct(cur.lu->solve(row_scale_.cwiseProduct(gamma(cur.q, dq, 0.0))));
    const Eigen::VectorXd predicted = cur.q + h * dq + 0.5 * h * h * ddq;
    Solved next;
    next.theta = std::abs(remaining) <= step ? theta : cur.theta + h;
    next.q = predicted;
    // Corrector: chord iterations with the factor at the current solution (the predictor is within
    // O(h^3), so a few converge without a new LU), then full Newton if they do not.
    its = chord(next.q, next.theta, *cur.lu) ? 0 : newton(next.q, next.theta, kNewtonIterations);
    // The corrector must stay small against the step (else it may have found another branch),
    // and det Phi_q must keep its sign (else the step crossed a singular position).
    bool ok = its >= 0 && next.q.allFinite() && scaled(next.q - predicted) <= 0.1 * scaled(predicted - cur.q) + 1e-9 * scale_;
    if (ok) {
      next.lu = factor(next.q, &next.det_sign);
      ok = next.det_sign == cur.det_sign;
    }
    if (ok) {
      cur = std::move(next);
      step = std::min(kMaxStep, 2 * step);
      continue;
    }
    step *= 0.5;
    if (step < kMinStep) {
      const Eigen::MatrixXd Js = scaled_jacobian(cur.q);
      if (its < 0)
        fail_motion(fmt::format("Newton on the loop-closure equations does not converge near {}: the linkage "
                                "locks up or cannot assemble further",
                                singular_loop(Js)),
                    cur.theta, t);
      fail_motion(fmt::format("the linkage passes a toggle position ({} is singular) and would change its "
                              "assembly branch",
                              singular_loop(Js)),
                  cur.theta, t);
    }
  }
  return cur;
}

LinkagePose LinkageKinematics::pose(const DriveValue& d, double t) const {
  if (!std::isfinite(d.theta) || !std::isfinite(d.omega) || !std::isfinite(d.alpha))
    throw KinematicsError(fmt::format("the drive is not finite at t = {:.6g} s", t));
  LinkagePose s;
  s.t = t, s.drive = d;
  Factor lu;
  if (cache_.empty()) throw KinematicsError("the linkage was not assembled");
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const Solved* from = &cache_.front();
    for (const Solved& c : cache_)
      if (std::abs(c.theta - d.theta) < std::abs(from->theta - d.theta)) from = &c;
    Solved reached = continue_to(*from, d.theta, t);
    s.q = reached.q;
    lu = reached.lu;
    if (cache_.size() < 2) cache_.push_back(std::move(reached));
    else cache_[1] = std::move(reached);
  }
  // The toggle test on the scaled Jacobian Js = Dr Phi_q Dc (angles in metres).
  const double rc = lu->rcond();
  if (!(rc >= kToggleRcond)) {
    fail_motion(fmt::format("the linkage is at a toggle or lock-up position ({} is singular, rcond {:.3g}): the joint "
                            "forces are unbounded",
                            singular_loop(scaled_jacobian(s.q)), rc),
                d.theta, t);
  }
  // Phi_q q' = nu  <=>  Js (Dc^-1 q') = Dr nu; the same for q''.
  Eigen::VectorXd nu = Eigen::VectorXd::Zero(rows_);
  nu[drive_row_] = d.omega;
  s.qd = col_scale_.cwiseProduct(lu->solve(row_scale_.cwiseProduct(nu)));
  s.qdd = col_scale_.cwiseProduct(lu->solve(row_scale_.cwiseProduct(gamma(s.q, s.qd, d.alpha))));
  s.factor = std::move(lu);
  return s;
}

Eigen::Vector2d LinkageKinematics::point(const LinkagePose& s, int body, const Eigen::Vector2d& p) const {
  return s.q.segment<2>(3 * body) + rotate(s.q[3 * body + 2], p);
}
Eigen::Vector2d LinkageKinematics::point_velocity(const LinkagePose& s, int body, const Eigen::Vector2d& p) const {
  return s.qd.segment<2>(3 * body) + s.qd[3 * body + 2] * perp(rotate(s.q[3 * body + 2], p));
}
Eigen::Vector2d LinkageKinematics::point_acceleration(const LinkagePose& s, int body, const Eigen::Vector2d& p) const {
  const Eigen::Vector2d rp = rotate(s.q[3 * body + 2], p);
  const double w = s.qd[3 * body + 2];
  return s.qdd.segment<2>(3 * body) + s.qdd[3 * body + 2] * perp(rp) - w * w * rp;
}

const Eigen::Vector2d& LinkageKinematics::local_point(int body, const std::string& name) const {
  const auto& pts = spec_.bodies[body].points;
  const auto it = std::find(pts.begin(), pts.end(), name);
  if (it == pts.end()) throw LinkageSpecError("", "'" + spec_.bodies[body].name + "' has no point '" + name + "'");
  return local_[body][it - pts.begin()];
}

std::pair<Eigen::Vector2d, double> LinkageKinematics::inertia_load(const LinkagePose& s, int i,
                                                                   const Eigen::Vector2d& gravity) const {
  const LinkageBody& b = spec_.bodies[i];
  const double w = s.qd[3 * i + 2], al = s.qdd[3 * i + 2];
  // The weight m_j g enters as a frame acceleration -g: a_j - g for every mass.
  const Eigen::Vector2d a0 = s.qdd.segment<2>(3 * i) - gravity;
  const Eigen::Vector2d S = rotate(s.q[3 * i + 2], b.first_moment);
  // sum_j -m_j a_j, a_j = a0 + alpha k x (R p_j) - omega^2 R p_j; moment about the origin.
  const Eigen::Vector2d force = -(b.mass * a0 + al * perp(S) - w * w * S);
  const double moment = -(cross(S, a0) + b.second_moment * al);
  return {force, moment};
}

double LinkageKinematics::toggle_measure(const LinkagePose& s) const {
  // The column norms of Js = Dr Phi_q Dc, from its entries.
  Eigen::VectorXd norms = Eigen::VectorXd::Zero(rows_);
  emit_jacobian(s.q, [&](int r, int c, double v) {
    const double w = v * row_scale_[r] * col_scale_[c];
    norms[c] += w * w;
  });
  norms = norms.cwiseSqrt();
  // The LU pose() made of the same Js, when there is one.
  Factor lu = s.factor;
  if (!lu) {
    double sign = 0;
    lu = factor(s.q, &sign);
  }
  return lu->det_over(norms);
}

double LinkageKinematics::drive_torque_of(const LinkagePose& s, const Eigen::VectorXd& D) const {
  Factor lu = s.factor;
  if (!lu) {
    double sign = 0;
    lu = factor(s.q, &sign);
  }
  const Eigen::VectorXd mu = lu->solve_transpose(col_scale_.cwiseProduct(D));
  return -row_scale_[drive_row_] * mu[drive_row_];
}

LinkageReactions LinkageKinematics::reactions(const LinkagePose& s, const Eigen::Vector2d& gravity,
                                              const Eigen::VectorXd* applied) const {
  Eigen::VectorXd D(3 * body_count());
  for (int i = 0; i < body_count(); ++i) {
    const auto [f, m] = inertia_load(s, i, gravity);
    D.segment<3>(3 * i) << f.x(), f.y(), m;
  }
  if (applied) D += *applied;
  LinkageReactions r;
  // J^T lambda = D  <=>  Js^T (Dr^-1 lambda) = Dc D, with Js = Dr J Dc.
  Factor lu = s.factor;
  if (!lu) {
    double sign = 0;
    lu = factor(s.q, &sign);
  }
  const Eigen::VectorXd rhs = col_scale_.cwiseProduct(D);
  const Eigen::VectorXd mu = lu->solve_transpose(rhs);
  r.lambda = row_scale_.cwiseProduct(mu);
  r.joint.resize(spec_.joints.size());
  for (std::size_t j = 0; j < spec_.joints.size(); ++j) {
    const int row = joint_rows_[j].first;
    if (spec_.joints[j].kind == LinkageJointKind::revolute) {
      r.joint[j] = r.lambda.segment<2>(row);  // -dPhi/dr_second^T lambda = +lambda
    } else {
      const int a = first_body_[j];
      const Eigen::Vector2d nrm = a < 0 ? perp(guide_dir_[j]) : perp(unit(s.q[3 * a + 2]));
      r.joint[j] = -r.lambda[row] * nrm;
    }
  }
  r.drive_torque = -r.lambda[drive_row_];
  return r;
}

// ----------------------------------------------------------------------------------------------
// Description

std::string LinkageKinematics::topology_text() const {
  std::string out;
  int revolute = 0, prismatic = 0;
  for (const auto& j : spec_.joints) (j.kind == LinkageJointKind::revolute ? revolute : prismatic)++;
  std::vector<std::string> items;
  for (const auto& b : spec_.bodies) {
    const char* what = b.kind == LinkageBodyKind::block ? "block"
                       : b.kind == LinkageBodyKind::body ? "rigid body"
                       : b.flexible                      ? "flexible link"
                                                         : "rigid link";
    items.push_back(fmt::format("{} ({}, {})", b.name, what, fmt::join(b.points, "-")));
  }
  out += fmt::format("bodies       {}: {}\n", body_count(), fmt::join(items, ", "));
  items.clear();
  for (const auto& j : spec_.joints)
    items.push_back(j.kind == LinkageJointKind::revolute
                        ? fmt::format("{} (revolute {}-{})", j.name, j.first, j.second)
                        : fmt::format("{} (prismatic, {} on {})", j.name, j.second, j.first));
  out += fmt::format("joints       {}: {}\n", spec_.joints.size(), fmt::join(items, ", "));
  out += fmt::format("mobility     {} (Gruebler: 3 x {} - 2 x {}), {} independent loop{}, driven joint {}\n", mobility_,
                     body_count(), revolute + prismatic, loop_count(), loop_count() == 1 ? "" : "s",
                     spec_.driven_joint);
  // Four-bar loops: cycles of four members (ground counts) joined by four revolute joints.
  const int n = body_count(), nj = static_cast<int>(spec_.joints.size());
  auto member_length = [&](int body, int j1, int j2) {
    if (body < 0) return (ground_point_[j1] - ground_point_[j2]).norm();
    const Eigen::Vector2d p1 = joint_local_[j1][first_body_[j1] == body ? 0 : 1];
    const Eigen::Vector2d p2 = joint_local_[j2][first_body_[j2] == body ? 0 : 1];
    return (p1 - p2).norm();
  };
  auto other = [&](int j, int body) { return first_body_[j] == body ? second_body_[j] : first_body_[j]; };
  auto name = [&](int body) { return body < 0 ? std::string("ground") : spec_.bodies[body].name; };
  std::set<std::vector<int>> seen;
  for (int j0 = 0; j0 < nj; ++j0)
    for (int j1 = 0; j1 < nj; ++j1)
      for (int j2 = 0; j2 < nj; ++j2)
        for (int j3 = 0; j3 < nj; ++j3) {
          const int js[4] = {j0, j1, j2, j3};
          bool ok = true;
          for (int k = 0; k < 4 && ok; ++k) ok = spec_.joints[js[k]].kind == LinkageJointKind::revolute;
          if (!ok) continue;
          std::vector<int> key(js, js + 4);
          std::sort(key.begin(), key.end());
          if (std::adjacent_find(key.begin(), key.end()) != key.end() || seen.count(key)) continue;
          // members m0 --j0-- m1 --j1-- m2 --j2-- m3 --j3-- m0
          int m[4];
          m[0] = first_body_[j0], m[1] = second_body_[j0];
          bool fits = false;
          for (int flip = 0; flip < 2 && !fits; ++flip) {
            if (flip) std::swap(m[0], m[1]);
            if (first_body_[j1] != m[1] && second_body_[j1] != m[1]) continue;
            m[2] = other(j1, m[1]);
            if (first_body_[j2] != m[2] && second_body_[j2] != m[2]) continue;
            m[3] = other(j2, m[2]);
            const bool closes = (first_body_[j3] == m[3] && second_body_[j3] == m[0]) ||
                                (first_body_[j3] == m[0] && second_body_[j3] == m[3]);
            std::set<int> distinct(m, m + 4);
            fits = closes && distinct.size() == 4;
          }
          if (!fits) continue;
          seen.insert(key);
          const double len[4] = {member_length(m[0], j3, j0), member_length(m[1], j0, j1), member_length(m[2], j1, j2),
                                 member_length(m[3], j2, j3)};
          // Classify with the driven link as crank when it is in the loop with its frame.
          // The crank is the driven joint's moving body (ground may be listed either side).
          int da = first_body_[drive_joint_], db = second_body_[drive_joint_];
          if (db < 0) std::swap(da, db);
          int ci = -1, gi = -1;
          for (int k = 0; k < 4; ++k) {
            if (m[k] == db) ci = k;
            if (m[k] == da) gi = k;
          }
          std::string cls, range;
          const bool adjacent = ci >= 0 && gi >= 0 && (std::abs(ci - gi) == 1 || std::abs(ci - gi) == 3);
          if (adjacent) {
            const int dir = (ci - gi + 4) % 4 == 1 ? 1 : -1;  // crank follows the frame in the loop order
            const double crank = len[ci], coupler = len[(ci + dir + 4) % 4], rocker = len[(ci + 2 * dir + 4) % 4],
                         frame = len[gi];
            cls = grashof_class(crank, coupler, rocker, frame);
            // Crank angles where |pin - far frame pivot| lies in [|coupler - rocker|, coupler + rocker].
            const double lo = std::abs(coupler - rocker), hi = coupler + rocker;
            const double cmin = (crank * crank + frame * frame - hi * hi) / (2 * crank * frame);
            const double cmax = (crank * crank + frame * frame - lo * lo) / (2 * crank * frame);
            if (cmin > -1 || cmax < 1) {
              const double a1 = deg(std::acos(std::clamp(cmax, -1.0, 1.0))), a2 = deg(std::acos(std::clamp(cmin, -1.0, 1.0)));
              const std::string span = cmax >= 1    ? fmt::format("{:.4g} to {:.4g} deg", -a2, a2)
                                       : cmin <= -1 ? fmt::format("{:.4g} to {:.4g} deg", a1, 360 - a1)
                                                    : fmt::format("{:.4g} to {:.4g} deg or {:.4g} to {:.4g} deg", a1,
                                                                  a2, -a2, -a1);
              range = ", the crank cannot turn fully: its angle from the line of its frame pivots stays within " + span;
            }
          } else {
            std::array<double, 4> l{len[0], len[1], len[2], len[3]};
            std::sort(l.begin(), l.end());
            const double tol = 1e-12 * l[3];
            cls = std::abs(l[0] + l[3] - l[1] - l[2]) <= tol ? "change-point"
                  : l[0] + l[3] < l[1] + l[2]                ? "Grashof"
                                                             : "non-Grashof";
          }
          out += fmt::format("four-bar     {}-{}-{}-{} (joints {}, {}, {}, {}; lengths {:.6g}, {:.6g}, {:.6g}, {:.6g} m): {}{}\n",
                             name(m[0]), name(m[1]), name(m[2]), name(m[3]), spec_.joints[j3].name,
                             spec_.joints[j0].name, spec_.joints[j1].name, spec_.joints[j2].name, len[0], len[1],
                             len[2], len[3], cls, range);
        }
  (void)n;
  return out;
}

}  // namespace flexlink

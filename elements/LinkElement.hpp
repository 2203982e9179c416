#pragma once
// A flexible link as the global system sees it: a block of DOFs that contributes its part of
// M, C, K(t) and F(t). The element never knows which integrator runs; it is told the rigid motion
// of its chord frame and the rigid hinge loads that couple it to its neighbours.
//
// Frame: origin at the link's start hinge, x along the chord to the far hinge, y = x turned +90 deg.
// Deflections v are along y; v = 0 at both hinges (for elements pinned at the chord ends).
//
// DOFs: the element has dofs() local DOFs, numbered 0..dofs()-1; the elastic model maps them to
// global DOFs through its DofMap (shared hinge DOFs allowed) and hands the element its local values.
// Output mapping: the element turns its local DOF values (and its current rigid coupling, set by
// update()) into values at named stations along the chord: output_fields() says which of
// deflection, slope, bending moment, axial force, bending stress, axial stress and the combined
// extreme-fibre stresses it provides; output() computes them. Recorder, report, state checks and
// summary use only this mapping (docs/yaml.md lists the files).
#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace flexlink {

// The fields an element's output mapping may provide (bit flags, combined with |).
enum OutputField : unsigned {
  kDeflection = 1u,   // m, transverse (chord y) deflection
  kSlope = 2u,        // rad, dv/dx
  kMoment = 4u,       // N m, bending moment, seed sign convention
  kAxialForce = 8u,   // N, chord-x force in the link, tension positive
  kStress = 16u,      // Pa, outer-fibre bending stress |M| c / I with the sign of M
  kAxialStress = 32u,     // Pa, N / A, tension positive (needs the section's area)
  kCombinedStress = 64u,  // Pa, extreme-fibre stresses of bending and axial force together:
                          // stress_max = N/A + |M| c/I, stress_min = N/A - |M| c/I (needs c and A)
};

// Values at an element's stations (station_count() each); only the requested fields are written
// (kCombinedStress writes stress_max and stress_min).
struct StationOutput {
  Eigen::VectorXd deflection, slope, moment, axial_force, stress, axial_stress, stress_max, stress_min;
};

// Extreme-fibre stresses from the moment, the axial force and the section: out.stress_max/min =
// N/A +- |M| c/I (the fibre on the tension side of the bending, and the one on its compression side).
inline void combined_stress(const Eigen::VectorXd& moment, const Eigen::VectorXd& axial, double area,
                            double stress_per_moment, StationOutput& out) {
  const Eigen::ArrayXd axial_part = axial.array() / area, bending = moment.array().abs() * stress_per_moment;
  out.stress_max = (axial_part + bending).matrix();
  out.stress_min = (axial_part - bending).matrix();
}
// The same with a section per station (a stepped link): area and c/I of each station.
inline void combined_stress(const Eigen::VectorXd& moment, const Eigen::VectorXd& axial, const Eigen::VectorXd& area,
                            const Eigen::VectorXd& stress_per_moment, StationOutput& out) {
  const Eigen::ArrayXd axial_part = axial.array() / area.array(),
                       bending = moment.array().abs() * stress_per_moment.array();
  out.stress_max = (axial_part + bending).matrix();
  out.stress_min = (axial_part - bending).matrix();
}

// Rigid motion of a link's chord frame at one instant.
struct LinkMotion {
  double theta = 0, omega = 0, alpha = 0;  // chord angle (rad), its rate and acceleration
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();      // start hinge, global frame (m)
  Eigen::Vector2d origin_acc = Eigen::Vector2d::Zero();  // its acceleration (m/s^2)
  // The gravitational acceleration (global, m/s^2; scene key `gravity`, default none) the link's
  // masses carry: every rigid-body load uses origin_acc - gravity in place of origin_acc (d'Alembert:
  // -m (a - g) = -m a + m g), the elastic loads and the rigid reactions alike.
  Eigen::Vector2d gravity = Eigen::Vector2d::Zero();
};

// Rigid-body hinge loads acting on the link (rigid-reaction coupling).
struct LinkCoupling {
  double axial_start = 0;   // Q_O: chord-x component of the hinge force on the link at its start (N)
  double start_moment = 0;  // bending moment at the start hinge, seed sign convention (N m);
                            // the crank carries the drive torque T there: M(0) = -T
  // One transverse point force between the hinges (a sliding block bearing on the link): its
  // chord-y component (N) acting on the link at `point_station` (m from the start hinge,
  // 0 <= station <= L). 0 = none. Its direction comes from the rigid motion (first order).
  double point_force = 0;
  double point_station = 0;
  // Applied forces on the link (process loads, springs and dampers: loads/LoadSet.hpp), each at a
  // station (m from the start hinge, 0 <= station <= L) with its chord-x (axial) and chord-y
  // (transverse) components (N). Empty without such loads. A force at a held hinge loads the
  // rigid reactions only; the elements share the others to their DOFs like the point force.
  struct StationForce {
    double station = 0, axial = 0, transverse = 0;
    // A force on a slider or block at this end of the link: the hinge force there carries it
    // already, so its chord-x part does not change the link's tension (it loads a sliding DOF).
    bool carried = false;
  };
  std::vector<StationForce> station_forces{};
};

class LinkElement {
 public:
  virtual ~LinkElement() = default;

  virtual const std::string& name() const = 0;
  virtual int dofs() const = 0;
  virtual double length() const = 0;

  // Rigid inertia of the element's mass distribution about its start hinge, along the chord:
  // mass, first moment sum(m_j x_j), second moment sum(m_j x_j^2); payloads included (their
  // rotary inertia J in the second moment: sum(m_j x_j^2) + sum(J_p)).
  virtual double mass() const = 0;
  virtual double first_moment() const = 0;
  virtual double second_moment() const = 0;
  // Positions of the output stations along the chord (m), station_count() of them. For the
  // lumped_fd links they are the mass points (one per DOF); in general they need not be.
  virtual const Eigen::VectorXd& stations() const = 0;
  int station_count() const { return static_cast<int>(stations().size()); }
  // Which OutputField values output() can write (0: none, e.g. a rigid link).
  virtual unsigned output_fields() const = 0;
  // Writes the requested `fields` (a subset of output_fields()) at every station from the local DOF
  // values `dofs` (size dofs()) and the rigid state of the last update(). Resizes what it writes.
  virtual void output(Eigen::Ref<const Eigen::VectorXd> dofs, unsigned fields, StationOutput& out) const = 0;
  // Elastic displacement (m, global frame) of the link's start (which = 0) or far (1) hinge from the
  // local DOF values `dofs`, when that hinge's translation is a DOF of the element (a finite-element
  // link's shared or sliding hinge): writes it and returns true. Returns false, and leaves `out`,
  // when the hinge is held (every link pinned in its own chord frame, the default).
  virtual bool hinge_displacement(Eigen::Ref<const Eigen::VectorXd> dofs, int which, Eigen::Vector2d& out) const {
    (void)dofs, (void)which, (void)out;
    return false;
  }

  // The mechanism's rigid hinge forces (global, N; RigidState::hinge_force) before each update():
  // an element whose end is freed where it meets a rigid member (a finite-element link, see
  // model/HingeCoupling) loads that end with its share; every other element ignores them.
  virtual void set_hinge_forces(const std::vector<Eigen::Vector2d>& hinge_force) { (void)hinge_force; }

  // Rayleigh damping C = a M + b K_e, with K_e the constant elastic stiffness. Set once.
  virtual void set_damping(double a, double b) = 0;
  virtual bool is_symmetric() const = 0;  // its H block is symmetric for any coefficients
  // True when its mass block is diagonal (then M = apply(1, 0, 0, ones) elementwise).
  virtual bool mass_is_diagonal() const = 0;

  // Keeps (true, the default) or drops the centrifugal and axial-force stiffness. Set once.
  virtual void set_geometric_stiffness(bool on) = 0;

  // Evaluates the time-varying part (centrifugal and axial-force stiffness, loads) for the given
  // rigid motion. Returns true when a value of M, C or K changed since the previous call (the
  // first call returns true), so that a factorization of H can be reused when it did not.
  virtual bool update(const LinkMotion& motion, const LinkCoupling& coupling) = 0;

  // Local sparsity pattern of H = cM M + cC C + cK K (row, col), fixed for the element's life, in
  // column-major order with rows ascending (the order of a compressed-column matrix), so that the
  // system can write values() straight into its matrix.
  virtual const std::vector<std::pair<int, int>>& pattern() const = 0;
  // Values of H in pattern() order, written to out[0 .. pattern().size()).
  virtual void values(double cM, double cC, double cK, double* out) const = 0;
  // y = (cM M + cC C + cK K) x on the element's block.
  virtual void apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
                     Eigen::Ref<Eigen::VectorXd> y) const = 0;
  // F(t) on the element's block.
  virtual void load(Eigen::Ref<Eigen::VectorXd> f) const = 0;

  // Outer-fibre bending stress per unit moment, c / I (1/m^3); 0 when the section gives no c. A
  // stepped link: the largest over its sections, 0 when one gives no c (output() writes each
  // station's own M c/I).
  virtual double stress_per_moment() const = 0;
  // Bending moment (N m) at the stations for the local DOF values v: EI times the curvature.
  virtual void moment(Eigen::Ref<const Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> out) const = 0;
};

}  // namespace flexlink

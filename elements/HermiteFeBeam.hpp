#pragma once
// The finite-element link's mathematics ("hermite_fe"): a uniform planar frame discretised into k
// two-node elements in the link's rigid-body (chord) frame. Per node three DOFs: axial displacement
// u (linear shape functions), transverse displacement v and rotation phi = v' (cubic Hermite).
// docs/model.md ("Finite-element links") derives every matrix below.
//
// Per link, in the chord frame and linearised about the rigid motion (theta, omega, alpha, R''):
//     M q'' + C q' + [K_e + K_g(T) - omega^2 M_c] q = F(t)
//  - M: consistent mass (axial rho A h/6 [2 1; 1 2], Hermite rho A h/420 [...]) or the HRZ-lumped
//    diagonal (rho A h/2 per translation, rho A h^3/78 per rotation);
//  - K_e: EA/h and EI/h^3 [...]; C = a M + b K_e (Rayleigh, constant);
//  - K_g: integral of T(x) N'^T N' over the transverse shape functions, T(x) the tension of the
//    rigid motion: T(x) = -Q_O + rho A (R''.e_x) x - rho A omega^2 x^2 / 2 (quadratic, exact by
//    4-point Gauss);
//  - -omega^2 M_c: centrifugal softening of the chord frame, M_c the translational mass (M for the
//    consistent matrix, M without its rotational entries when lumped);
//  - F: work-equivalent d'Alembert loads of the rigid motion, -rho A (R''.e_x - omega^2 x) along u
//    and -rho A (R''.e_y + alpha x) along v, plus a transverse point force and a moment -M(0) on
//    the start node's rotation (the drive torque of a pinned crank).
// Coriolis (2 omega u', 2 omega v') and the skew alpha coupling are dropped: they make H
// unsymmetric, and their effect is second order in the bending equations (docs/model.md).
//
// End frames: the translations of the first and last node may be expressed in a frame turned by an
// angle beta from the chord (e.g. the global frame of a shared hinge, beta = -theta): the element
// then works with Q^T H Q, Q the rotation of those two translations. Interior nodes stay in the
// chord frame. This is how links with different chord angles share hinge translations.
//
// Stepped links and payloads (core/LinkLayout): the elements are spread over the pieces between
// breaks (segment boundaries, payloads), so that a node sits on every break; each piece has its
// own element length and section. A payload adds its mass to its node's translations and its
// rotary inertia to the node's rotation, its rigid d'Alembert load there, and its axial load to
// the tension T(x) (a step at the node). T(x) = -Q_O + (R''.e_x) m(x) - omega^2 S(x), m(x) and
// S(x) the mass left of x and its first moment: the uniform rod's quadratic plus a correction
// per element (docs/model.md, "Payloads and stepped links").
//
// No yaml-cpp here: the scene adapter (HermiteFeLink) fills HermiteFeProperties.
#include <Eigen/Core>

#include <array>
#include <utility>
#include <vector>

#include "core/LinkLayout.hpp"
#include "core/LinkSpec.hpp"
#include "elements/LinkElement.hpp"

namespace flexlink {

struct HermiteFeProperties {
  double length = 0;          // m
  double E = 0;               // Pa
  double area = 0;            // m^2
  double I = 0;               // m^4
  double mass = 0;            // kg (rho A L)
  double fibre_distance = 0;  // m, 0 = not known
  int elements = 0;           // k >= 1
  bool lumped_mass = false;   // HRZ-lumped instead of consistent
  // A stepped link (E, I, area, fibre_distance above are then its first segment's, mass their sum)
  // and payloads, as in LinkSpec; empty: uniform, none.
  std::vector<LinkSegment> segments;
  std::vector<Payload> payloads;
};

class HermiteFeBeam {
 public:
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  static constexpr int kNodeDofs = 3;  // u, v, phi
  static int u_dof(int node) { return 3 * node; }
  static int v_dof(int node) { return 3 * node + 1; }
  static int phi_dof(int node) { return 3 * node + 2; }

  explicit HermiteFeBeam(const HermiteFeProperties& p);

  // Elements: properties().elements spread over the layout's pieces, at least one each
  // (LinkLayout::distribute), so more than asked when there are more pieces.
  int elements() const { return ne_; }
  int nodes() const { return ne_ + 1; }
  int dofs() const { return 3 * (ne_ + 1); }
  double length() const { return L_; }
  double element_length() const { return h_; }  // of the first element (every one when uniform)
  double element_length(int e) const { return piece_[element_piece_[e]].h; }
  // Mass and rigid moments about the start hinge, payloads included: a uniform link m, m L / 2 and
  // m L^2 / 3; a stepped one the sum over its segments; payloads m_p, m_p x_p, m_p x_p^2 + J_p.
  double mass() const { return rigid_mass_; }
  double first_moment() const { return rigid_first_; }
  double second_moment() const { return rigid_second_; }
  double EI() const { return EI_; }  // of the first segment (the only one when uniform)
  double EA() const { return EA_; }
  const HermiteFeProperties& properties() const { return p_; }
  const LinkLayout& layout() const { return layout_; }
  // The section (index into layout().sections()) of element e, and the one that governs the stress
  // at node i (LinkLayout::governing of its two elements').
  int element_section(int e) const { return piece_[element_piece_[e]].section; }
  int node_section(int i) const;
  // Node positions x_i = i h along the chord (m).
  const Eigen::VectorXd& node_stations() const { return x_; }

  void set_damping(double a, double b) { damp_a_ = a, damp_b_ = b; }
  // A transverse support of the given stiffness (N/m, a penalty) that moves with the coupling's
  // point_station (a block held by its other member, sliding in the link's slot): it adds
  // k c c^T to K, c the Hermite shape functions at the station, and replaces the point force (the
  // block's rigid bearing force is then its reaction). 0 = none (the point force acts).
  void set_moving_support(double stiffness) { support_k_ = stiffness; }
  bool has_moving_support() const { return support_k_ > 0; }
  // The support's force on the beam at its station (N, chord y) for the DOF values q: -k v(s).
  double support_force(Eigen::Ref<const Eigen::VectorXd> q) const;
  void set_geometric_stiffness(bool on) { geometric_ = on; }
  // Angles (rad) from the chord to the frames of the start and far node translations; 0 = chord.
  void set_end_frames(double start, double end);

  // Evaluates the time-varying part for the rigid motion and hinge loads. Returns true when a
  // value of M, C or K changed since the previous call (the first call returns true).
  bool update(const LinkMotion& motion, const LinkCoupling& coupling);

  // Element matrices in the chord frame, DOFs (u1 v1 phi1 u2 v2 phi2), of the first element (every
  // one when uniform); payloads are not in them (they sit on the nodes).
  const Matrix6& element_mass() const { return piece_[0].me; }
  const Matrix6& element_elastic_stiffness() const { return piece_[0].ke; }
  // Time-varying stiffness K_g - omega^2 M_c of element e at the last update(), chord frame.
  Matrix6 element_varying_stiffness(int e) const;
  // H_e = cM M + cC C + cK K of element e in its DOF frames (end rotations applied).
  Matrix6 element_matrix(int e, double cM, double cC, double cK) const;
  // Work-equivalent load of element e in its DOF frames.
  Vector6 element_load(int e) const;

  // Local pattern of H (block tridiagonal with 3x3 node blocks), column-major, rows ascending.
  const std::vector<std::pair<int, int>>& pattern() const { return pattern_; }
  void values(double cM, double cC, double cK, double* out) const;
  void apply(double cM, double cC, double cK, Eigen::Ref<const Eigen::VectorXd> x,
             Eigen::Ref<Eigen::VectorXd> y) const;
  void load(Eigen::Ref<Eigen::VectorXd> f) const;

  // Tension T(x) of the rigid motion at the last update() (N, positive in tension); at a payload's
  // node, the value just right of it.
  double rigid_tension(double x) const;

  // Output at the nodes from the DOF values q (in the DOF frames):
  //  deflection relative to the deformed chord v(x) - v(0) - (v(L) - v(0)) x / L (m),
  //  slope relative to that chord v'(x) - (v(L) - v(0)) / L (rad),
  //  bending moment EI v'' (N m, seed sign: sagging positive), the mean of the two elements at an
  //  interior node; axial force EA u' (N, tension positive), likewise.
  struct NodalOutput {
    Eigen::VectorXd deflection, slope, moment, axial;
  };
  void nodal_output(Eigen::Ref<const Eigen::VectorXd> q, NodalOutput& out) const;
  // q in the chord frame (end rotations undone).
  Eigen::VectorXd to_chord_frame(Eigen::Ref<const Eigen::VectorXd> q) const;

 private:
  Matrix6 end_transform(int e) const;
  // The element holding station s (the last one for s = L).
  int element_at(double s) const;
  // The stepped link's and payloads' part of T(x) on element e as c0 + c1 s + c2 s^2 (s from the
  // element's start), for the rigid state of the last update(); zero when uniform.
  Eigen::Vector3d tension_correction(int e) const;

  HermiteFeProperties p_;
  LinkLayout layout_;
  bool uniform_;
  int ne_;
  double L_, h_, m_, rhoA_, EI_, EA_;  // rhoA_: the mean m / L (the uniform rod's)
  double rigid_mass_, rigid_first_, rigid_second_;
  Eigen::VectorXd x_;
  // The elements of one piece: equal length, one section.
  struct Piece {
    int section = 0;
    double h = 0, rhoA = 0, EI = 0, EA = 0;
    Matrix6 me = Matrix6::Zero(), mc = Matrix6::Zero(), ke = Matrix6::Zero();
    // s^k-weighted integrals over one element of N'_i N'_j for the 4 transverse shape functions,
    // k = 0, 1, 2 (s from the element's start): the geometric stiffness for a quadratic tension.
    std::array<Eigen::Matrix4d, 3> g{Eigen::Matrix4d::Zero(), Eigen::Matrix4d::Zero(), Eigen::Matrix4d::Zero()};
    // Integrals of N and s N over one element: linear (u) and Hermite (v, phi) shape functions,
    // ordered as the element's DOFs (entries of the other field zero).
    Vector6 pu0 = Vector6::Zero(), pu1 = Vector6::Zero(), pv0 = Vector6::Zero(), pv1 = Vector6::Zero();
  };
  std::vector<Piece> piece_;
  std::vector<int> element_piece_;  // per element
  // Non-uniform only: per element, the mass left of its start and its first moment (payloads on
  // that node or left of it included), for tension_correction().
  std::vector<double> mass_left_, moment_left_;
  // Payloads on nodes: node, mass, inertia, and the pattern() entries of its u, v, phi diagonal.
  struct NodeMass {
    int node = 0;
    double x = 0, mass = 0, inertia = 0;
    int entry[3] = {-1, -1, -1};
  };
  std::vector<NodeMass> node_mass_;
  // The interior elements' (1 .. k-2: no end frame) matrices assembled once on the pattern: M,
  // K_e, M_c and the tension parts. T(x) = t0 + t1 x + t2 x^2 gives on element e (x_e its start)
  // G_e = t0 g0 + t1 (x_e g0 + g1) + t2 (x_e^2 g0 + 2 x_e g1 + g2), so their K_g is
  // t0 A0 + t1 A1 + t2 A2 with constant A0, A1, A2: values() combines six arrays (five: M_c = M
  // when consistent) instead of rebuilding every element's 6 x 6 matrix; end elements are built.
  std::vector<double> interior_m_, interior_ke_, interior_mc_, interior_a0_, interior_a1_, interior_a2_;
  // Non-uniform: the tension correction acc_x (a0 g0 + a1 g1) - omega^2 (b0 g0 + b1 g1 + b2 g2) of the
  // interior elements as the two constant arrays it multiplies.
  std::vector<double> interior_ca_, interior_cb_;

  double damp_a_ = 0, damp_b_ = 0;
  bool geometric_ = true;
  bool first_update_ = true;
  double beta_start_ = 0, beta_end_ = 0;
  // Last rigid state: tension coefficients, omega^2, accelerations, end moment, point force.
  double t0_ = 0, t1_ = 0, t2_ = 0, omega2_ = 0;  // stiffness (0 with the geometric part off)
  double acc_geo_ = 0;                             // R''.e_x of the stiffness (0 with it off)
  double omega_load2_ = 0;                         // omega^2 of the centrifugal load
  double acc_x_ = 0, acc_y_ = 0, alpha_ = 0;
  double start_moment_ = 0, point_force_ = 0, point_station_ = 0;
  // Applied forces at stations (LinkCoupling::station_forces): consistent loads, and their chord-x
  // parts step the tension T(x) down by f beyond their station (geometric stiffness).
  std::vector<LinkCoupling::StationForce> station_forces_;
  bool axial_steps_ = false;  // some station force has a chord-x part (with the geometric part on)
  // The geometric stiffness of the tension steps on element e (transverse block, chord frame).
  Eigen::Matrix4d step_stiffness(int e) const;
  double support_k_ = 0;       // moving support's stiffness, 0 = none
  int support_element_ = -1;   // element holding the station at the last update(), -1 = none yet
  Vector6 support_c_ = Vector6::Zero();  // its constraint vector in the chord frame

  std::vector<std::pair<int, int>> pattern_;
  // Per element: index into values() of each of its 36 entries (column-major in the element).
  std::vector<std::array<int, 36>> position_;
};

}  // namespace flexlink

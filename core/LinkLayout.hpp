#pragma once
// The layout of a link along its chord, shared by every element: its sections (one for a uniform
// link, one per segment of a stepped link), its payloads (point masses, merged by position), and
// the pieces between consecutive "breaks" (the hinges, the segment boundaries and the payloads
// strictly between the hinges), over which an element spreads its mass points or finite elements
// (distribute()). The finite-element link puts a node at every break; the lumped_fd link fills every
// piece with its own grid of equal cells and puts a mass point on every payload inside the link
// (docs/model.md, "Payloads and stepped links").
#include <vector>

#include "core/LinkSpec.hpp"

namespace flexlink {

// One uniform stretch [x0, x1] of a link (m from the start hinge).
struct LinkSection {
  double x0 = 0, x1 = 0;
  double EI = 0;             // N m^2
  double EA = 0;             // N (0 when the area is not given)
  double mass = 0;           // kg, of the stretch
  double rhoA = 0;           // kg/m, mass / (x1 - x0)
  double area = 0;           // m^2, 0 = not given
  double stress_factor = 0;  // c / I (1/m^3), 0 = no fibre distance
};

// Payloads at one position, summed.
struct PointMass {
  double x = 0;        // m from the start hinge, in [0, L]
  double mass = 0;     // kg
  double inertia = 0;  // kg m^2 about its own centre
};

class LinkLayout {
 public:
  // Positions (segment boundaries, payloads, hinges) closer than kSamePoint L are the same point
  // (the rounding of lengths that sum to the link's); distinct points must be at least kMinGap L
  // apart (a shorter piece would hold an element or a mass-point cell far smaller than the others,
  // and its stiffness would swamp the link's: the factorization would lose the deflection).
  static constexpr double kSamePoint = 1e-9;
  static constexpr double kMinGap = 1e-3;

  // Reads the sections and payloads of `spec` (no segments: one section from E, I, area,
  // fibre_distance and mass). Throws InputError naming the segment or payload that breaks a rule
  // above (scenes are checked when read: parse_link builds a layout).
  explicit LinkLayout(const LinkSpec& spec);

  double length() const { return length_; }
  // One section and no payload: the link as it was before segments and payloads existed. The
  // elements keep their uniform formulas then (every output the same to the last bit).
  bool uniform() const { return sections_.size() == 1 && payloads_.empty(); }
  const std::vector<LinkSection>& sections() const { return sections_; }
  const std::vector<PointMass>& payloads() const { return payloads_; }

  // Pieces: [breaks()[p], breaks()[p+1]], p = 0 .. pieces()-1; breaks() starts at 0 and ends at L.
  int pieces() const { return static_cast<int>(breaks_.size()) - 1; }
  const std::vector<double>& breaks() const { return breaks_; }
  int piece_section(int p) const { return piece_section_[p]; }
  // The payload (index into payloads()) at break b, or -1.
  int payload_at_break(int b) const { return break_payload_[b]; }
  // The section boundary at break b: true for a boundary between two sections.
  bool section_boundary(int b) const { return b > 0 && b < pieces() && piece_section_[b - 1] != piece_section_[b]; }

  // `count` subdivisions over the pieces, as equal in length as whole numbers allow: at least one per
  // piece (so max(count, pieces()) in all), then each further one to the piece whose subdivisions
  // are the longest. One piece: {count}.
  std::vector<int> distribute(int count) const;

  // The section that governs the stress where sections a and b meet (a node or mass point on the
  // boundary): the one with the larger c/I (ties: the smaller area, then a).
  int governing(int a, int b) const;

  // Every section gives an area / a fibre distance.
  bool all_areas() const;
  bool all_fibre_distances() const;
  // The largest c/I over the sections; 0 when a section gives no fibre distance.
  double max_stress_factor() const;

  // Rigid inertia about the start hinge along the chord: the distributed mass (the sections as
  // uniform stretches: m, sum rhoA (x1^2 - x0^2)/2, sum rhoA (x1^3 - x0^3)/3) and the payloads
  // (sum m_p, sum m_p x_p, sum m_p x_p^2 + J_p).
  double distributed_mass() const;
  double distributed_first_moment() const;
  double distributed_second_moment() const;
  double payload_mass() const;
  double payload_first_moment() const;
  double payload_second_moment() const;

 private:
  double length_ = 0;
  std::vector<LinkSection> sections_;
  std::vector<PointMass> payloads_;
  std::vector<double> breaks_;
  std::vector<int> piece_section_, break_payload_;
};

}  // namespace flexlink

#pragma once
// A link's data as plain values (no YAML): what an element is built from. The scene reader fills it
// (parse_link() in core/Scene.hpp); code that builds elements directly fills it by hand.
#include <string>
#include <vector>

namespace flexlink {

// One segment of a non-uniform (stepped) link, from the previous segment's end (or the start
// hinge) along the chord: its own section and material (docs/yaml.md, `segments`).
struct LinkSegment {
  double length = 0;          // m, > 0
  double E = 0;               // Pa
  double I = 0;               // m^4
  double area = 0;            // m^2, 0 = not given
  double fibre_distance = 0;  // m, 0 = not known
  double mass = 0;            // kg, the segment's own
  std::string where;          // file:line:col of its entry, for errors
};

// A point mass carried by a link (a gear, a pulley, a tool): at `at` m from the start hinge along
// the chord, with its rotary inertia about its own centre (docs/yaml.md, `payloads`).
struct Payload {
  double at = 0;       // m, in [0, length]
  double mass = 0;     // kg, > 0
  double inertia = 0;  // kg m^2, >= 0
  std::string where;   // file:line:col of its entry, for errors
};

// One link's data after defaults are applied (scene-wide material/section, then link overrides).
struct LinkSpec {
  std::string name;
  double length = 0;          // m, hinge to hinge
  double mass = 0;            // kg; density*area*length unless given
  int mass_points = 0;        // N >= 1; 0 for a rigid link
  bool rigid = false;         // rigid: true -> no elastic DOFs, only its mass in the reactions
  double E = 0;               // Pa (0 for a rigid link)
  double I = 0;               // m^4, second moment of area about the bending axis (0 if rigid)
  double fibre_distance = 0;  // m, outer-fibre distance for stress; 0 = not known
  double area = 0;            // m^2, cross-section area (0 = not given); hermite_fe needs it (EA)
  int elements = 0;           // hermite_fe: number of elements k >= 1
  bool lumped_mass = false;   // hermite_fe: HRZ-lumped instead of consistent mass
  std::string where;          // file:line:col of the link's entry, for later errors
  // Non-uniform link: the segments from the start hinge to the far one (lengths summing to
  // `length`); empty = one uniform section (E, I, fibre_distance, area and mass above). When given,
  // E, I, fibre_distance and area above are the first segment's and mass is their sum.
  std::vector<LinkSegment> segments;
  // Point masses on the link (not in `mass`); core/LinkLayout.hpp places them.
  std::vector<Payload> payloads;
};

}  // namespace flexlink

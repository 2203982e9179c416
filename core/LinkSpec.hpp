#pragma once
// A link's data as plain values (no YAML): what an element is built from. The scene reader fills it
// (parse_link() in core/Scene.hpp); code that builds elements directly fills it by hand.
#include <string>

namespace flexlink {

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
  std::string where;          // file:line:col of the link's entry, for later errors
};

}  // namespace flexlink

#pragma once
// A link's fatigue properties as plain values (scene keys in the link's or the mechanism's
// `material`, docs/yaml.md "Fatigue"), and the scene's `fatigue` options; read and range-checked
// when the scene is loaded, used by the fatigue analysis (analyses/Fatigue, docs/fatigue.md).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/SceneReader.hpp"

namespace flexlink {

struct FatigueMaterial {
  double ultimate_strength = 0;  // S_u (Pa); 0 = not given
  double yield_strength = 0;     // S_y (Pa); 0 = not given
  double endurance_limit = 0;    // S_e (Pa) after the Marin factors, as given; 0 = not given
  // marin: {raw_endurance_limit: S_e' (Pa), surface: k_a, size: k_b, load: k_c, temperature: k_d,
  // reliability: k_e, miscellaneous: k_f} (each factor 1 unless given); raw 0 = no marin key.
  double raw_endurance_limit = 0;
  std::array<double, 6> marin{1, 1, 1, 1, 1, 1};
  double basquin_sigma_f = 0, basquin_b = 0;  // basquin: {sigma_f: Pa, b}; sigma_f 0 = not given
  std::vector<std::pair<double, double>> sn_table;  // sn_table: [[cycles, Pa], ...]; empty = not given
  std::string where;  // file:line:col of the material map (for a missing key)
  std::string path;   // its scene path, e.g. "mechanism.material"
};

// Allows the keys of a material map (E, density and the fatigue keys) and checks the fatigue ones:
// an InputError naming file:line:col for a key out of its range.
void check_material_keys(const SceneNode& material);
// The fatigue properties of link `name` (mechanism.links.<name>.material, else mechanism.material).
FatigueMaterial link_fatigue_material(const SceneNode& mechanism, const std::string& name);

// The scene's `fatigue: {mean_stress: goodman | gerber | soderberg | swt}` (default goodman);
// checks the map.
std::string fatigue_mean_stress(const SceneNode& root);

}  // namespace flexlink

#include "core/FatigueMaterial.hpp"

#include <fmt/format.h>

namespace flexlink {

namespace {

constexpr const char* kMarinFactors[6] = {"surface", "size", "load", "temperature", "reliability", "miscellaneous"};

FatigueMaterial read(const SceneNode& m) {
  m.allow({"E", "density", "ultimate_strength", "yield_strength", "endurance_limit", "marin", "basquin", "sn_table"});
  FatigueMaterial f;
  f.where = m.where();
  f.path = m.path();
  f.ultimate_strength = m.positive("ultimate_strength", 0);
  f.yield_strength = m.positive("yield_strength", 0);
  if (f.ultimate_strength > 0 && f.yield_strength > f.ultimate_strength)
    m.at("yield_strength").fail(fmt::format("the yield strength ({:.6g} Pa) exceeds the ultimate strength ({:.6g} Pa)",
                                            f.yield_strength, f.ultimate_strength));
  if (m.has("endurance_limit") && m.has("marin"))
    m.at("marin").fail("give either endurance_limit (after the Marin factors) or marin with the raw value, not both");
  f.endurance_limit = m.positive("endurance_limit", 0);
  if (auto k = m.find("marin")) {
    k->allow({"raw_endurance_limit", "surface", "size", "load", "temperature", "reliability", "miscellaneous"});
    f.raw_endurance_limit = k->at("raw_endurance_limit").positive();
    for (int i = 0; i < 6; ++i) {
      f.marin[i] = k->positive(kMarinFactors[i], 1);
      if (f.marin[i] > 1.2)
        k->at(kMarinFactors[i]).fail(fmt::format("a Marin factor above 1.2 ({:.6g}) is outside the textbook range "
                                                 "(Shigley 6-9: each factor is at most about 1.1)",
                                                 f.marin[i]));
    }
  }
  const double se = f.endurance_limit > 0 ? f.endurance_limit
                                          : f.raw_endurance_limit * f.marin[0] * f.marin[1] * f.marin[2] * f.marin[3] *
                                                f.marin[4] * f.marin[5];
  if (f.ultimate_strength > 0 && se >= f.ultimate_strength) {
    const SceneNode where = m.has("endurance_limit") ? m.at("endurance_limit") : m.at("marin");
    where.fail(fmt::format("the endurance limit ({:.6g} Pa) must be below the ultimate strength ({:.6g} Pa)", se,
                           f.ultimate_strength));
  }
  if (m.has("basquin") && m.has("sn_table")) m.at("sn_table").fail("give either basquin or sn_table, not both");
  if (auto b = m.find("basquin")) {
    b->allow({"sigma_f", "b"});
    f.basquin_sigma_f = b->at("sigma_f").positive();
    f.basquin_b = b->at("b").number();
    if (!(f.basquin_b > -1 && f.basquin_b < 0))
      b->at("b").fail(fmt::format("the Basquin exponent b must lie in (-1, 0) (sigma_a = sigma_f (2N)^b falls with N; "
                                  "steels about -0.05 to -0.15), not {:.6g}",
                                  f.basquin_b));
    if (se > 0 && f.basquin_sigma_f < se)
      b->at("sigma_f").fail("sigma_f (the amplitude at one reversal) must be at least the endurance limit");
  }
  if (auto t = m.find("sn_table")) {
    const std::vector<SceneNode> rows = t->items();
    if (rows.size() < 2) t->fail("an S-N table needs at least two rows [cycles, Pa]");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::vector<SceneNode> row = rows[i].items();
      if (row.size() != 2) rows[i].fail("expected a row [cycles, stress amplitude in Pa]");
      const double n = row[0].positive(), s = row[1].positive();
      if (n < 1) row[0].fail("cycles to failure must be at least 1");
      if (i > 0 && !(n > f.sn_table.back().first)) row[0].fail("cycles must increase from row to row");
      if (i > 0 && !(s < f.sn_table.back().second)) row[1].fail("the stress amplitude must decrease from row to row");
      f.sn_table.emplace_back(n, s);
    }
  }
  return f;
}

}  // namespace

void check_material_keys(const SceneNode& material) { read(material); }

FatigueMaterial link_fatigue_material(const SceneNode& mechanism, const std::string& name) {
  auto m = mechanism.at("links").at(name).find("material");
  if (!m) m = mechanism.find("material");
  if (!m) mechanism.at("links").at(name).fail("no material: give mechanism.material or a material for this link");
  return read(*m);
}

std::string fatigue_mean_stress(const SceneNode& root) {
  const auto f = root.find("fatigue");
  if (!f) return "goodman";
  f->allow({"mean_stress"});
  return f->choice("mean_stress", "goodman", {"goodman", "gerber", "soderberg", "swt"});
}

}  // namespace flexlink

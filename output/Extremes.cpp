#include "output/Extremes.hpp"

#include <cmath>

#include "output/Fields.hpp"

namespace flexlink {

namespace {
// The largest |value| per field of one step at t (stations 1-based), strictly larger wins: the
// earliest step and station of a tie.
void update_extremes(ExtremeSet& x, const StationOutput& out, unsigned fields, int n, double t) {
  if (fields & kDeflection)
    for (int p = 0; p < n; ++p) {
      const double d = std::abs(out.deflection[p]);
      if (d > x.max_deflection) x.max_deflection = d, x.max_deflection_point = p + 1, x.max_deflection_t = t;
    }
  if (fields & kMoment)
    for (int p = 0; p < n; ++p) {
      const double m = std::abs(out.moment[p]);
      if (m > x.max_moment) x.max_moment = m, x.max_moment_point = p + 1, x.max_moment_t = t;
    }
  if (fields & kStress)
    for (int p = 0; p < n; ++p) {
      const double s = std::abs(out.stress[p]);
      if (s > x.max_stress) x.max_stress = s, x.max_stress_point = p + 1, x.max_stress_t = t;
    }
}
}  // namespace

Extremes::Extremes(const Scene& scene, const ElasticModel& model, bool with_moment) : model_(model) {
  const int links = model.element_count();
  links_.resize(links);
  fields_.assign(links, 0u);
  values_.resize(links);
  for (int k = 0; k < links; ++k) {
    const LinkElement& e = model.element(k);
    LinkExtremes& x = links_[k];
    x.name = e.name();
    x.rigid = e.dofs() == 0;
    x.has_moment = with_moment && reports_moment(scene.output, e);
    x.has_stress = reports_stress(scene.output, e);
    x.has_settled = scene.output.extremes_after.has_value();
    fields_[k] = (e.output_fields() & kDeflection) | (x.has_moment ? kMoment : 0u) | (x.has_stress ? kStress : 0u);
  }
  // A step counts as settled from extremes_after on, to rounding of the step times.
  settled_ = scene.output.extremes_after.has_value();
  if (settled_) settled_from_ = *scene.output.extremes_after - 1e-9 * scene.dt();
}

void Extremes::observe(double t, const Vector& u) {
  const bool settled = settled_ && t >= settled_from_;
  for (int k = 0; k < model_.element_count(); ++k) {
    const unsigned fields = fields_[k];
    if (!fields) continue;
    const LinkElement& e = model_.element(k);
    model_.local_values(k, u, local_);
    StationOutput& out = values_[k];
    e.output(local_, fields, out);
    const int n = e.station_count();
    update_extremes(links_[k], out, fields, n, t);
    if (settled) update_extremes(links_[k].settled, out, fields, n, t);
  }
}

}  // namespace flexlink

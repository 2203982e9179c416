#include "core/LinkLayout.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace flexlink {

namespace {

LinkSection section_of(double x0, double x1, double E, double I, double area, double fibre, double mass) {
  LinkSection s;
  s.x0 = x0, s.x1 = x1;
  s.EI = E * I;
  s.EA = E * area;
  s.mass = mass;
  s.rhoA = mass / (x1 - x0);
  s.area = area;
  s.stress_factor = I > 0 ? fibre / I : 0.0;
  return s;
}

std::string place(const std::string& where, const std::string& name) { return where.empty() ? name : where; }

}  // namespace

LinkLayout::LinkLayout(const LinkSpec& spec) : length_(spec.length) {
  const double L = spec.length, same = kSamePoint * L, gap = kMinGap * L;
  if (spec.segments.empty()) {
    sections_.push_back(section_of(0.0, L, spec.E, spec.I, spec.area, spec.fibre_distance, spec.mass));
  } else {
    double x = 0, total = 0;
    for (const LinkSegment& s : spec.segments) total += s.length;
    if (!(std::abs(total - L) <= same))
      throw InputError(place(spec.where, spec.name),
                       fmt::format("link {}: its segments' lengths sum to {} m, but the link is {} m long", spec.name, total, L));
    for (std::size_t k = 0; k < spec.segments.size(); ++k) {
      const LinkSegment& s = spec.segments[k];
      if (!(s.length >= gap))
        throw InputError(place(s.where, spec.name),
                         fmt::format("link {}: a segment of {} m is shorter than {} of the link's length ({} m)", spec.name,
                                     s.length, kMinGap, gap));
      const double x1 = k + 1 == spec.segments.size() ? L : x + s.length;
      sections_.push_back(section_of(x, x1, s.E, s.I, s.area, s.fibre_distance, s.mass));
      x = x1;
    }
  }
  // Payloads: snapped onto the hinges and the section boundaries within kSamePoint L, merged when
  // they meet, and at least kMinGap L from every other distinct point.
  std::vector<double> fixed{0.0};
  for (const LinkSection& s : sections_) fixed.push_back(s.x1);
  struct Item {
    PointMass p;
    std::string where;
  };
  std::vector<Item> items;
  for (const Payload& p : spec.payloads) {
    if (!(p.at >= 0 && p.at <= L))
      throw InputError(place(p.where, spec.name),
                       fmt::format("link {}: a payload at {} m is off the link (0 to {} m from its start hinge)", spec.name,
                                   p.at, L));
    if (!(p.mass > 0) || !(p.inertia >= 0) || !std::isfinite(p.mass) || !std::isfinite(p.inertia))
      throw InputError(place(p.where, spec.name),
                       fmt::format("link {}: a payload needs a mass > 0 and an inertia >= 0", spec.name));
    double x = p.at;
    for (double f : fixed)
      if (std::abs(x - f) <= same) x = f;
    items.push_back({{x, p.mass, p.inertia}, p.where});
  }
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.p.x < b.p.x; });
  std::vector<std::string> where;
  for (const Item& it : items) {
    if (!payloads_.empty() && std::abs(it.p.x - payloads_.back().x) <= same) {
      payloads_.back().mass += it.p.mass;
      payloads_.back().inertia += it.p.inertia;
      continue;
    }
    payloads_.push_back(it.p);
    where.push_back(it.where);
  }
  // Breaks: the hinges, the section boundaries, the payloads strictly inside; too close ones refused.
  struct Break {
    double x;
    int payload;
  };
  std::vector<Break> br;
  for (double f : fixed) br.push_back({f, -1});
  for (std::size_t k = 0; k < payloads_.size(); ++k) {
    const double x = payloads_[k].x;
    auto on = std::find_if(br.begin(), br.end(), [&](const Break& b) { return b.x == x; });
    if (on != br.end()) {
      on->payload = static_cast<int>(k);
      continue;
    }
    for (double f : fixed)
      if (std::abs(x - f) < gap)
        throw InputError(place(where[k], spec.name),
                         fmt::format("link {}: a payload at {} m is {:.3g} m from {} at {} m: closer than {} of the link's "
                                     "length; put it there, or at least {:.3g} m away",
                                     spec.name, x, std::abs(x - f), f == 0 || f == L ? "the hinge" : "the segment boundary", f,
                                     kMinGap, gap));
    if (k > 0 && x - payloads_[k - 1].x < gap)
      throw InputError(place(where[k], spec.name),
                       fmt::format("link {}: a payload at {} m is {:.3g} m from the payload at {} m: closer than {} of the "
                                   "link's length; put both at one position, or at least {:.3g} m apart",
                                   spec.name, x, x - payloads_[k - 1].x, payloads_[k - 1].x, kMinGap, gap));
    br.push_back({x, static_cast<int>(k)});
  }
  std::sort(br.begin(), br.end(), [](const Break& a, const Break& b) { return a.x < b.x; });
  for (const Break& b : br) breaks_.push_back(b.x), break_payload_.push_back(b.payload);
  // A payload on a hinge is no break of its own, but stays recorded (break 0 or the last).
  for (int p = 0; p < pieces(); ++p) {
    const double mid = 0.5 * (breaks_[p] + breaks_[p + 1]);
    int s = 0;
    while (s + 1 < static_cast<int>(sections_.size()) && mid > sections_[s].x1) ++s;
    piece_section_.push_back(s);
  }
}

std::vector<int> LinkLayout::distribute(int count) const {
  const int n = pieces();
  if (n == 1) return {count};
  std::vector<int> k(n);
  int total = 0;
  for (int p = 0; p < n; ++p) {
    const double ideal = count * (breaks_[p + 1] - breaks_[p]) / length_;
    k[p] = std::max(1, static_cast<int>(std::floor(ideal)));
    total += k[p];
  }
  auto spacing = [&](int p, int c) { return (breaks_[p + 1] - breaks_[p]) / c; };
  while (total < count) {  // one more to the piece whose subdivisions are the longest
    int best = 0;
    for (int p = 1; p < n; ++p)
      if (spacing(p, k[p]) > spacing(best, k[best])) best = p;
    ++k[best], ++total;
  }
  while (total > count) {  // one fewer from the piece whose subdivisions stay the shortest
    int best = -1;
    for (int p = 0; p < n; ++p)
      if (k[p] > 1 && (best < 0 || spacing(p, k[p] - 1) < spacing(best, k[best] - 1))) best = p;
    if (best < 0) break;  // one per piece: more than count
    --k[best], --total;
  }
  return k;
}

int LinkLayout::governing(int a, int b) const {
  const LinkSection &sa = sections_[a], &sb = sections_[b];
  if (sb.stress_factor != sa.stress_factor) return sb.stress_factor > sa.stress_factor ? b : a;
  return sb.area < sa.area ? b : a;
}

bool LinkLayout::all_areas() const {
  return std::all_of(sections_.begin(), sections_.end(), [](const LinkSection& s) { return s.area > 0; });
}
bool LinkLayout::all_fibre_distances() const {
  return std::all_of(sections_.begin(), sections_.end(), [](const LinkSection& s) { return s.stress_factor > 0; });
}
double LinkLayout::max_stress_factor() const {
  if (!all_fibre_distances()) return 0;
  double f = 0;
  for (const LinkSection& s : sections_) f = std::max(f, s.stress_factor);
  return f;
}

double LinkLayout::distributed_mass() const {
  double m = 0;
  for (const LinkSection& s : sections_) m += s.mass;
  return m;
}
double LinkLayout::distributed_first_moment() const {
  double S = 0;
  for (const LinkSection& s : sections_) S += s.rhoA * (s.x1 * s.x1 - s.x0 * s.x0) / 2;
  return S;
}
double LinkLayout::distributed_second_moment() const {
  double S = 0;
  for (const LinkSection& s : sections_) S += s.rhoA * (s.x1 * s.x1 * s.x1 - s.x0 * s.x0 * s.x0) / 3;
  return S;
}
double LinkLayout::payload_mass() const {
  double m = 0;
  for (const PointMass& p : payloads_) m += p.mass;
  return m;
}
double LinkLayout::payload_first_moment() const {
  double S = 0;
  for (const PointMass& p : payloads_) S += p.mass * p.x;
  return S;
}
double LinkLayout::payload_second_moment() const {
  double S = 0;
  for (const PointMass& p : payloads_) S += p.mass * p.x * p.x + p.inertia;
  return S;
}

}  // namespace flexlink

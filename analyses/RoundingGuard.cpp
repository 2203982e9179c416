#include "analyses/RoundingGuard.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>

#include "analyses/FrozenModes.hpp"
#include "analyses/LowestModes.hpp"
#include "analyses/HighestFrequency.hpp"
#include "analyses/Simulation.hpp"
#include "core/Error.hpp"

namespace flexlink {

std::vector<RoundingLoss> rounding_losses(Model& model, const std::function<void()>& interrupt) {
  ElasticModel& sys = *model.system;
  std::vector<RoundingLoss> out;
  if (!sys.symmetric() || !sys.mass_is_diagonal()) return out;
  sys.set_time(0.0);
  ModesOptions first;
  first.count = 1;
  for (const BlockModes& b : frozen_modes(sys, first, ModesRun{interrupt, false})) {
    // lambda_max: Gershgorin's bound max_i sum_j |K_ij| / m_i (eigenvalue_bound, O(nnz)), which
    // for a lumped_fd link's stencil is lambda_max to O(1/N^2) and otherwise above it (the
    // estimate errs on the safe side); the same bound `modes` refuses a frequency with.
    const double lambda1 = b.omega[0] * std::abs(b.omega[0]), lambda_max = eigenvalue_bound(sys, b.block);
    if (!(lambda_max > 0) || !std::isfinite(lambda_max)) continue;
    RoundingLoss r;
    r.names = sys.elements_name(b.block.offset, b.block.size);
    r.dofs = b.block.size;
    r.lambda_1 = lambda1, r.lambda_max = lambda_max;
    const double ratio = lambda1 != 0 ? lambda_max / std::abs(lambda1) : std::numeric_limits<double>::infinity();
    r.error = std::numeric_limits<double>::epsilon() * ratio;
    r.digits = std::log10(ratio);
    out.push_back(r);
  }
  return out;
}

namespace {

// The scene key that sets a link's resolution: mechanism.links.<name>.mass_points (or elements).
std::optional<SceneNode> resolution_key(const Scene& scene, const std::string& link, long* points) {
  const auto links = scene.mechanism.find("links");
  if (!links || !links->is_map() || !links->has(link)) return std::nullopt;
  const SceneNode l = links->at(link);
  if (!l.is_map()) return std::nullopt;
  for (const char* key : {"mass_points", "elements"})
    if (auto n = l.find(key)) {
      try {
        *points = std::lround(n->number());
      } catch (const std::exception&) {
      }
      return n;
    }
  return l;
}

}  // namespace

namespace {

// The guard's words for one block: what is lost and what to use instead.
struct Advice {
  std::string what, advice;
  std::optional<SceneNode> key;
};
Advice advice_for(const Scene& scene, const RoundingLoss& r) {
  long points = r.dofs;
  Advice a;
  a.key = resolution_key(scene, r.names, &points);
  // e grows like N^4: the points that bring it to kWarnRoundingError.
  const double keep = std::floor(static_cast<double>(points) * std::pow(kWarnRoundingError / r.error, 0.25));
  a.what = fmt::format(
      "the {}'s {} points (a block of {} DOFs) lose about {:.1f} of double precision's 15.9 digits "
      "(lambda_max / lambda_1 = {:.3g}): rounding alone moves its results by about {:.2g} relative",
      r.names, points, r.dofs, r.digits, r.lambda_max / std::abs(r.lambda_1), r.error);
  a.advice = fmt::format("at most about {:.0f} points keep it below {:g} (it grows like N^4), or use element: hermite_fe",
                         keep, kWarnRoundingError);
  return a;
}

}  // namespace

std::vector<std::string> rounding_warnings(const Scene& scene, Model& model, const std::function<void()>& interrupt) {
  std::vector<std::string> out;
  for (const RoundingLoss& r : rounding_losses(model, interrupt))
    if (r.error > kWarnRoundingError) {
      const Advice a = advice_for(scene, r);
      out.push_back(fmt::format("{}; {}", a.what, a.advice));
    }
  return out;
}

void require_rounding(const Scene& scene, Model& model, const std::function<void()>& interrupt) {
  for (const RoundingLoss& r : rounding_losses(model, interrupt))
    if (r.error > kRefuseRoundingError) {
      const Advice a = advice_for(scene, r);
      const std::string message = fmt::format("{}, beyond the {:g} this analysis accepts; {}", a.what,
                                              kRefuseRoundingError, a.advice);
      if (a.key) a.key->fail(message);
      throw InputError(scene.mechanism.where(), message);
    }
}

}  // namespace flexlink

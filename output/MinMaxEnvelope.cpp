#include "output/MinMaxEnvelope.hpp"

#include <cmath>
#include <stdexcept>

namespace flexlink {

MinMaxEnvelope::MinMaxEnvelope(std::size_t max_buckets) : max_buckets_(max_buckets) {
  if (max_buckets < 2) throw std::invalid_argument("MinMaxEnvelope: at least 2 buckets");
}

void MinMaxEnvelope::merge(Bucket& into, const Bucket& b) {
  if (b.y_min < into.y_min) into.y_min = b.y_min, into.x_min = b.x_min;
  if (b.y_max > into.y_max) into.y_max = b.y_max, into.x_max = b.x_max;
  into.n += b.n;
}

void MinMaxEnvelope::add(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  ++samples_;
  const Bucket one{x, y, x, y, 1};
  if (buckets_.empty() || buckets_.back().n >= per_bucket_)
    buckets_.push_back(one);
  else
    merge(buckets_.back(), one);
  if (buckets_.size() > max_buckets_) {
    std::vector<Bucket> merged;
    for (std::size_t i = 0; i < buckets_.size(); i += 2) {
      merged.push_back(buckets_[i]);
      if (i + 1 < buckets_.size()) merge(merged.back(), buckets_[i + 1]);
    }
    buckets_ = std::move(merged);
    per_bucket_ *= 2;
  }
}

void MinMaxEnvelope::points(std::vector<double>& x, std::vector<double>& y) const {
  x.clear(), y.clear();
  for (const Bucket& b : buckets_) {
    const bool min_first = b.x_min <= b.x_max;
    x.push_back(min_first ? b.x_min : b.x_max), y.push_back(min_first ? b.y_min : b.y_max);
    if (b.x_min != b.x_max) x.push_back(min_first ? b.x_max : b.x_min), y.push_back(min_first ? b.y_max : b.y_min);
  }
}

}  // namespace flexlink

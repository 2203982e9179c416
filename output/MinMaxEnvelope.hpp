#pragma once
// A bounded picture of a long time series for the report's time plots: the samples are grouped in
// buckets of equal count, and each bucket keeps its smallest and its largest value with their
// times. When there are more than `max_buckets` buckets, neighbours are merged pairwise (the bucket
// size doubles), so memory stays bounded for any run length and every extreme survives: a peak that
// lasts a single step is drawn at its full height, where keeping every k-th sample would miss it.
#include <cstddef>
#include <vector>

namespace flexlink {

class MinMaxEnvelope {
 public:
  explicit MinMaxEnvelope(std::size_t max_buckets = 512);

  // Adds a sample; x (time) ascending. A non-finite y is not kept (nothing non-finite is drawn).
  void add(double x, double y);

  // The points to draw, in x order: each bucket's minimum and maximum (one point when they are the
  // same sample).
  void points(std::vector<double>& x, std::vector<double>& y) const;

  long samples() const { return samples_; }
  long per_bucket() const { return per_bucket_; }
  std::size_t buckets() const { return buckets_.size(); }

 private:
  struct Bucket {
    double x_min = 0, y_min = 0, x_max = 0, y_max = 0;
    long n = 0;
  };
  static void merge(Bucket& into, const Bucket& b);

  std::size_t max_buckets_;
  std::vector<Bucket> buckets_;
  long per_bucket_ = 1, samples_ = 0;
};

}  // namespace flexlink

// Memory bandwidth of one core, STREAM-like (J. D. McCalpin's four kernels plus a read-only sum),
// for the roofline estimate of the time loop in docs/performance.md. Each array holds N doubles
// (default 2^23 = 64 MB, far beyond the caches); every kernel runs R times (default 15) and the
// median and the best time are reported as GB/s. Bytes counted as STREAM counts them: the
// arrays read plus the arrays written (a write that misses the cache also reads its line first,
// so the traffic on the bus of copy, scale, add and triad is higher than counted, by 1/2, 1/2, 1/3
// and 1/3). The first pass over every array is outside the timing (first-touch page faults). Times
// are the thread's CPU time (CLOCK_THREAD_CPUTIME_ID): on a shared machine the wall time also
// counts the time the thread waited for a core.
//   build/bench/stream_bandwidth [N] [R]
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : (1L << 23);
  const int reps = argc > 2 ? std::atoi(argv[2]) : 15;
  if (n < 1000 || reps < 1) {
    std::fprintf(stderr, "usage: stream_bandwidth [N >= 1000] [R >= 1]\n");
    return 2;
  }
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.5);
  const double s = 3.0;
  volatile double sink = 0;
  struct Kernel {
    const char* name;
    int arrays;  // arrays read + arrays written, as STREAM counts
  };
  const Kernel kernels[] = {{"copy   c = a", 2}, {"scale  b = s c", 2}, {"add    c = a + b", 3},
                            {"triad  a = b + s c", 3}, {"sum    s += a", 1}};
  std::vector<std::vector<double>> times(5);
  for (int r = 0; r < reps; ++r) {
    for (int k = 0; k < 5; ++k) {
      const double t0 = cpu_seconds();
      double* __restrict pa = a.data();
      double* __restrict pb = b.data();
      double* __restrict pc = c.data();
      switch (k) {
        case 0: for (long i = 0; i < n; ++i) pc[i] = pa[i]; break;
        case 1: for (long i = 0; i < n; ++i) pb[i] = s * pc[i]; break;
        case 2: for (long i = 0; i < n; ++i) pc[i] = pa[i] + pb[i]; break;
        case 3: for (long i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i]; break;
        default: {  // eight partial sums: the adds' latency does not limit the reads
          double t[8] = {0, 0, 0, 0, 0, 0, 0, 0};
          for (long i = 0; i + 8 <= n; i += 8)
            for (int q = 0; q < 8; ++q) t[q] += pa[i + q];
          sink = sink + t[0] + t[1] + t[2] + t[3] + t[4] + t[5] + t[6] + t[7];
        }
      }
      const double t1 = cpu_seconds();
      if (r > 0) times[k].push_back(t1 - t0);  // the first repetition touches the pages
    }
    // Keep the values bounded and the arrays live.
    for (long i = 0; i < n; i += 4096) a[i] = 1.0, b[i] = 2.0, c[i] = 0.5;
  }
  std::printf("%ld doubles per array (%.0f MB), %d timed repetitions\n", n, n * 8e-6, reps - 1);
  std::printf("%-20s %12s %12s\n", "kernel", "median GB/s", "best GB/s");
  for (int k = 0; k < 5; ++k) {
    std::vector<double>& t = times[k];
    if (t.empty()) continue;
    std::sort(t.begin(), t.end());
    const double bytes = 8.0 * n * kernels[k].arrays;
    std::printf("%-20s %12.1f %12.1f\n", kernels[k].name, bytes / t[t.size() / 2] * 1e-9, bytes / t.front() * 1e-9);
  }
  return sink == 12345.678 ? 1 : 0;
}

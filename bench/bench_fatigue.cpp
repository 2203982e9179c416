// The cost of `flexlink fatigue` against the steady state alone (docs/fatigue.md, "Cost"): per
// scene, steady_cycle with an in-memory recording of the summary's extremes only (what `steady`
// computes before writing its files) against fatigue_cycle (the same steady state, the fibre
// stresses at every step and the rainflow count of every station and fibre), in memory, no files.
// Interleaved repetitions; medians of thread CPU time and wall time; the ratio fatigue / steady.
//   build/bench/bench_fatigue [repetitions [case]]   (case: 0, 1, 2; default all)
#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "analyses/Fatigue.hpp"
#include "analyses/SteadyRun.hpp"
#include "output/Recorder.hpp"

using namespace flexlink;

namespace {

double thread_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The extremes only, as the Python module's steady() without rows.
class ExtremesOnly : public CycleRecording {
 public:
  void start(const Scene& scene, const ElasticModel& model) override { rows_.emplace(scene, model); }
  void record(const RigidState&, const Vector&) override {}
  void observe(double t, const Vector& u) override { rows_->observe(t, u); }
  const std::vector<LinkExtremes>& extremes() const override { return rows_->extremes(); }

 private:
  std::optional<RecordRows> rows_;
};

const std::vector<std::string> kMaterial{
    "mechanism.material.ultimate_strength=400e6", "mechanism.material.endurance_limit=2e6",
    "mechanism.material.basquin={sigma_f: 700e6, b: -0.1}", "damping.rayleigh_stiffness=1e-5"};

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(3, std::atoi(argv[1])) : 21;
  struct Case {
    std::string name, file;
    std::vector<std::string> overrides;
  };
  const std::string in = FLEXLINK_SOURCE_DIR "/input/";
  std::vector<Case> cases{
      {"Ellenbroek slider-crank, lumped_fd rod N = 21, 720 steps/rev", in + "slider_crank_ellenbroek.yaml", {}},
      {"seed four-bar at 20 rad/s, lumped_fd, 200 steps/rev", in + "vesal_fourbar.yaml",
       {"mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}",
        "mechanism.section={I: 2.0e-10, area: 5.0265e-5, fibre_distance: 0.004}",
        "time={revolutions: 1, steps_per_revolution: 200}"}},
      {"seed four-bar at 20 rad/s, hermite_fe (coupled), 200 steps/rev", in + "vesal_fourbar_fe.yaml",
       {"mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}",
        "time={revolutions: 1, steps_per_revolution: 200}"}},
  };
  const int only = argc > 2 ? std::atoi(argv[2]) : -1;
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    if (only >= 0 && static_cast<int>(ci) != only) continue;
    const Case& c = cases[ci];
    std::vector<std::string> o = c.overrides;
    o.insert(o.end(), kMaterial.begin(), kMaterial.end());
    const Scene scene = load_scene(c.file, o);
    std::vector<double> steady_cpu, fatigue_cpu, steady_wall, fatigue_wall;
    double life = 0;
    for (int r = 0; r < reps; ++r) {
      ExtremesOnly rec;
      double c0 = thread_cpu();
      auto w0 = std::chrono::steady_clock::now();
      const CycleSummary s = steady_cycle(scene, {}, rec);
      steady_cpu.push_back(thread_cpu() - c0);
      steady_wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
      c0 = thread_cpu();
      w0 = std::chrono::steady_clock::now();
      const FatigueSummary f = fatigue_cycle(scene, {});
      fatigue_cpu.push_back(thread_cpu() - c0);
      fatigue_wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
      (void)s;
      for (const LinkFatigue& l : f.links)
        if (l.has_life) life = l.life_revolutions;
    }
    fmt::print("{}:\n  steady {:.3f} ms, fatigue {:.3f} ms CPU: ratio {:.3f} (wall {:.3f} / {:.3f} ms: {:.3f}); "
               "medians of {}; last link's life {:.4g} rev\n",
               c.name, 1e3 * median(steady_cpu), 1e3 * median(fatigue_cpu), median(fatigue_cpu) / median(steady_cpu),
               1e3 * median(steady_wall), 1e3 * median(fatigue_wall), median(fatigue_wall) / median(steady_wall), reps,
               life);
  }
}

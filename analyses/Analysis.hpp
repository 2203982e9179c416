#pragma once
// One interface for the analyses of a scene at constant speed: `flexlink steady`, `modes`, `sweep`
// are entries of one registry (analyses()), which the CLI iterates to make its commands and
// through which it runs them. An analysis checks the scene before any work (check()), then runs
// with a context that holds the scene, the options, the output directory and a cancel token,
// writes its output set (staged and published with summary.json last, output/ResultDoc) and
// returns the lines the CLI prints.
//
// Adding one (docs/extending.md): a class in its own file of analyses/, an entry in analyses()
// (analyses/Analysis.cpp), its tests; options beyond the shared ones are declared in app/main.cpp.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analyses/SteadyRun.hpp"
#include "core/Scene.hpp"

namespace flexlink {

// Asked between the steps of every phase (the time steps of both shooting revolutions, each
// frozen instant, each speed of a sweep): when cancellation was requested (Ctrl-C) check() throws,
// through `raise`, with the phase named by where() (formatted only then), and the analysis
// publishes nothing.
class CancelToken {
 public:
  CancelToken() = default;
  CancelToken(std::function<bool()> requested, std::function<void(const std::string&)> raise)
      : requested_(std::move(requested)), raise_(std::move(raise)) {}
  bool requested() const { return requested_ && requested_(); }
  template <class Where>
  void check(const Where& where) const {
    if (requested()) raise_(where());
  }
  explicit operator bool() const { return static_cast<bool>(requested_); }

 private:
  std::function<bool()> requested_;
  std::function<void(const std::string&)> raise_;
};

struct AnalysisContext {
  const Scene& scene;                   // read with the overrides
  std::string scene_file;               // as given: a sweep reads it again at each speed
  std::vector<std::string> overrides;   // --set
  std::filesystem::path out_dir;
  CycleOptions cycle;                   // steps per revolution, modes, angles, report
  SweepOptions sweep;                   // sweep: speeds, jobs, harmonics (its cycle is `cycle`)
  CancelToken cancel;
  std::function<void(int, int)> progress;  // sweep: after each speed (done, total); may throw
};

struct AnalysisResult {
  std::vector<std::string> files;  // as published, summary.json last
  std::vector<std::string> lines;  // what the CLI prints on stdout, one line each
  std::vector<std::string> warnings;  // what it prints on stderr, each as "flexlink: warning: ..."
};

class Analysis {
 public:
  virtual ~Analysis() = default;
  virtual std::string name() const = 0;  // the command
  virtual std::string help() const = 0;  // its line in `flexlink --help`
  // Whether it steps through a revolution (the CLI's --steps-per-rev applies).
  virtual bool shooting() const { return true; }
  // Refuses a scene the analysis cannot run (InputError at the scene key) before any work: the
  // constant-speed analyses need drive.law: constant_speed.
  virtual void check(const AnalysisContext& c) const { constant_speed(c.scene); }
  virtual AnalysisResult run(AnalysisContext& c) const = 0;
};

// The registry, in the order of the CLI's help: steady, modes, sweep. Built once, immutable.
const std::vector<std::unique_ptr<const Analysis>>& analyses();
// The entry named `name` (nullptr when there is none).
const Analysis* find_analysis(const std::string& name);

}  // namespace flexlink

// The compiled half of the Python package `flexlink` (docs/python.md): scenes read and checked by
// the same code as the CLI, a run recorded in memory through output/Recorder's RecordRows (the
// numbers deflection.csv holds, bit for bit), the constant-speed analyses through
// analyses/SteadyRun's in-memory entry points (steady_cycle, modes_cycle, sweep_cycles: the code
// the CLI's file writers call), and the CLI's errors as Python exceptions.
//
// Threads: a run (and steady, modes, sweep) releases the GIL from the moment its scene is read
// until its arrays are handed over, so runs in several Python threads use several cores. A run in
// the main thread takes the GIL back every 50 ms to let Python handle a pending signal (Ctrl-C
// raises KeyboardInterrupt there; the run is abandoned after a whole step; steady and sweep look
// between their steps through CycleOptions::between_steps).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "analyses/MotionWatch.hpp"
#include "analyses/SceneChecks.hpp"
#include "analyses/Simulation.hpp"
#include "analyses/RunAccuracy.hpp"
#include "analyses/Stability.hpp"
#include "analyses/CycleChecks.hpp"
#include "analyses/SteadyRun.hpp"
#include "analyses/Fatigue.hpp"
#include "app/SpeedRange.hpp"
#include "core/Error.hpp"
#include "core/Scene.hpp"
#include "core/SceneReader.hpp"
#include "output/Recorder.hpp"
#include "output/Report.hpp"

namespace py = pybind11;

namespace flexlink {
namespace {

// ---------------------------------------------------------------------------------------------
// Exceptions: flexlink.Error (RuntimeError) is the base of every error flexlink raises on purpose;
// SceneError (also a ValueError) is bad input, what the CLI reports with exit code 2; its subclass
// KinematicsError is a linkage that cannot make the scene's motion (exit code 1 in the CLI, one of
// the bad inputs all the same); NumericalError is a solution that broke down.
PyObject* g_error = nullptr;
PyObject* g_scene_error = nullptr;
PyObject* g_kinematics_error = nullptr;
PyObject* g_numerical_error = nullptr;

// Thrown from inside a run once Python has a pending exception from a signal handler
// (KeyboardInterrupt); carries nothing, the Python error indicator holds the exception.
struct PythonSignal {};

// ---------------------------------------------------------------------------------------------
// Python values -> YAML nodes. Scalars keep the text a YAML file would hold: an int as its digits,
// a float as repr() (the shortest text that reads back to the same double), a bool as true/false.
// Nodes built here carry no file position, so errors about them name the scene, not a line.
YAML::Node to_yaml(const py::handle& value, const std::string& path);

std::string float_text(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return py::repr(py::float_(x)).cast<std::string>();
}

[[noreturn]] void type_error(const std::string& path, const py::handle& value) {
  throw py::type_error(fmt::format("'{}': cannot be a {} (give numbers, text, booleans, lists and dicts)", path,
                                   py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
}

YAML::Node to_yaml(const py::handle& value, const std::string& path) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value)) return YAML::Node(float_text(value.cast<double>()));
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [k, v] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k))
        throw py::type_error(fmt::format("'{}': keys must be text, found {}", path, py::repr(k).cast<std::string>()));
      const std::string key = k.cast<std::string>();
      map[key] = to_yaml(v, path.empty() ? key : path + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const auto& item : value) seq.push_back(to_yaml(item, fmt::format("{}[{}]", path, i++)));
    return seq;
  }
  // numpy scalars and arrays (np.float64 is a float already; np.int64, np.bool_ and arrays are not).
  const py::module_ numpy = py::module_::import("numpy");
  if (py::isinstance(value, numpy.attr("generic")) || py::isinstance(value, numpy.attr("ndarray")))
    return to_yaml(value.attr("tolist")(), path);
  type_error(path, value);
}

// A copy with fresh nodes: same content, no file positions (YAML::Clone would give every node the
// position 1:1).
YAML::Node fresh_copy(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar: return YAML::Node(node.Scalar());
    case YAML::NodeType::Sequence: {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (const auto& item : node) seq.push_back(fresh_copy(item));
      return seq;
    }
    case YAML::NodeType::Map: {
      YAML::Node map(YAML::NodeType::Map);
      for (const auto& kv : node) map[kv.first.Scalar()] = fresh_copy(kv.second);
      return map;
    }
    default: return YAML::Node(YAML::NodeType::Null);
  }
}

std::string emit_flow(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// ---------------------------------------------------------------------------------------------
// A scene as the Python module holds it: the text it was read from (a file's contents, or a
// dict's tree written as YAML) and the --set overrides applied since. Every change is checked at
// once by reading the whole scene again, as the CLI would read it.
class PyScene {
 public:
  PyScene(std::string file, std::string text, bool positions, std::vector<std::string> overrides = {})
      : file_(std::move(file)), text_(std::move(text)), positions_(positions), overrides_(std::move(overrides)) {}

  static PyScene from_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "cannot open the scene file");
    std::stringstream text;
    text << in.rdbuf();
    PyScene s(path, text.str(), true);
    s.check();
    return s;
  }

  static PyScene from_dict(const py::dict& d, const std::string& name) {
    PyScene s(name, emit_flow(to_yaml(d, "")), false);
    s.check();
    return s;
  }

  // The checked scene (load_scene's checks; the mechanism's and integrator's keys are checked
  // by build_model()).
  Scene scene() const { return scene_with({}); }
  // The scene with further overrides after its own (a sweep's speed); touches no Python object.
  Scene scene_with(const std::vector<std::string>& extra) const {
    YAML::Node root = parse_scene(text_, file_);
    if (!positions_) root = fresh_copy(root);
    std::vector<std::string> all = overrides_;
    all.insert(all.end(), extra.begin(), extra.end());
    return load_scene(scene_tree(root, file_, all), file_);
  }

  // What `flexlink validate` checks before it walks the motion: every key, the built model, the
  // report options and the output selection (analyses/SceneChecks).
  void check() const {
    const Scene s = scene();
    Model m = build_model(s);
    check_outputs(s, *m.system);
  }

  // Applies "key=value" overrides; on any error the scene stays as it was.
  void set(const std::vector<std::string>& overrides) {
    const std::size_t before = overrides_.size();
    overrides_.insert(overrides_.end(), overrides.begin(), overrides.end());
    try {
      check();
    } catch (...) {
      overrides_.resize(before);
      throw;
    }
  }

  const std::string& file() const { return file_; }
  const std::string& text() const { return text_; }
  bool positions() const { return positions_; }
  const std::vector<std::string>& overrides() const { return overrides_; }

 private:
  std::string file_;
  std::string text_;
  bool positions_;  // text is the file's: errors name file:line:col
  std::vector<std::string> overrides_;
};

// The override text for scene.set(key, value): text as given (exactly like --set key=text),
// anything else written as YAML.
std::string override_text(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::str>(value)) return key + "=" + value.cast<std::string>();
  return key + "=" + emit_flow(to_yaml(value, key));
}

// ---------------------------------------------------------------------------------------------
// Between steps: is Python asking to stop? Only the main thread handles signals; it takes the
// GIL at most every 50 ms to look.
class SignalCheck {
 public:
  SignalCheck() {
    const py::module_ threading = py::module_::import("threading");
    main_ = threading.attr("current_thread")().is(threading.attr("main_thread")());
  }
  // Called from the thread that made it (other threads, e.g. a sweep's, return at once).
  void operator()() {
    if (!main_ || std::this_thread::get_id() != thread_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(50)) return;
    last_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw PythonSignal{};
  }

 private:
  bool main_ = false;
  std::thread::id thread_ = std::this_thread::get_id();
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// The recorded rows of a run, one row-major block per field; the numpy arrays are views on them.
struct RunData {
  long rows = 0;
  std::vector<double> time, deflection, moment, stress, reactions;  // reactions: T, then hinges
  std::vector<double> loads;  // loads.csv's columns (a mechanism with loads or springs)
  std::vector<double> crank_deg;  // steady: the crank angle of each row (deg)
  std::vector<std::string> field_columns, stress_columns, reaction_columns, load_columns;
  bool has_deflection = false, has_moment = false, has_stress = false, has_reactions = false, has_loads = false;
  py::dict summary;
};

// The columns of `rows` into out, and room for `expected` recorded rows (0: rows not kept).
void start_rows(const RecordRows& rows, long expected, RunData& out) {
  const OutputSpec& spec = rows.spec();
  out.field_columns = rows.field_columns();
  out.stress_columns = rows.stress_columns();
  out.reaction_columns = rows.reaction_columns();
  out.has_deflection = spec.deflection, out.has_moment = spec.moment;
  out.has_stress = spec.stress, out.has_reactions = spec.reactions;
  out.load_columns = rows.load_columns();
  out.has_loads = !rows.loads().empty();
  if (expected > 0) {
    // A run's recording: build_model() has checked that it fits kMaxOutputBytes.
    const auto n = static_cast<std::size_t>(expected);
    out.time.reserve(n);
    out.deflection.reserve(n * rows.deflection().size());
    out.moment.reserve(n * rows.moment().size());
    out.stress.reserve(n * rows.stress().size());
    out.reactions.reserve(n * rows.reactions().size());
    out.loads.reserve(n * rows.loads().size());
  }
}

// The rows of the last compute() appended to out.
void append_rows(const RecordRows& rows, RunData& out) {
  auto append = [](std::vector<double>& to, const std::vector<double>& row) { to.insert(to.end(), row.begin(), row.end()); };
  out.time.push_back(rows.t());
  append(out.deflection, rows.deflection());
  append(out.moment, rows.moment());
  append(out.stress, rows.stress());
  append(out.reactions, rows.reactions());
  append(out.loads, rows.loads());
  ++out.rows;
}

RunSummary run_in_memory(const PyScene& ps, const Scene& given, bool force, bool record, RunData& out,
                         SignalCheck& signals) {
  // As `flexlink run`: one model for the stability check, the accuracy's coarser runs (and the step
  // of time.steps: auto, analyses/RunAccuracy) and the run; the run's clock starts after them.
  Scene scene = given;
  Model model = build_model(scene);
  provisional_steps(scene, model);
  if (!force) require_stable_step(scene, model);
  prepare_run_accuracy(scene, model, [&signals] { signals(); });
  RunPeakTracker peaks(scene, *model.system);
  const long factorizations_before = model.solver->factorizations();
  const auto start = std::chrono::steady_clock::now();
  RecordRows rows(scene, *model.system);
  RunSummary r;
  r.scene = ps.file();
  r.mechanism = model.mechanism->describe();
  r.integrator = model.integrator->name();
  r.dofs = static_cast<int>(model.system->size());
  r.steps = scene.steps;
  r.t_end = scene.t_end;
  r.dt = scene.dt();
  const OutputSpec& spec = rows.spec();
  start_rows(rows, record ? scene.steps / spec.every + 2 : 0, out);
  long step = 0;
  simulate(scene, model, [&](const State& s, const RigidState& rigid) {
    peaks.observe(s);
    rows.observe(rigid.t, s.u);  // the extremes see every computed step, as run's
    if (recorded_step(step, scene.steps, spec.every)) {
      rows.compute(rigid, s.u);
      if (record) append_rows(rows, out);
      ++r.recorded;
    }
    signals();
    ++step;
  });
  r.solver = model.solver->used_name();
  r.factorizations = model.solver->factorizations() - factorizations_before;  // as run's: the reported run's
  r.integrator_steps = model.integrator->statistics().steps;
  r.rejected_steps = model.integrator->statistics().rejected;
  r.links = rows.extremes();
  r.extremes_after = scene.output.extremes_after;
  r.warnings = run_warnings(scene, model, r.links);  // as run's summary.json
  apply_run_accuracy(scene, model, peaks.peaks(), r.links, r.warnings);
  r.accuracy = model.accuracy;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// A result document (output/ResultDoc) as Python values: dicts in the document's order, lists,
// None for null and for a number that is not finite (summary.json's null).
py::object to_python(const ResultDoc& d) {
  switch (d.kind()) {
    case ResultDoc::Kind::null: return py::none();
    case ResultDoc::Kind::boolean: return py::bool_(d.boolean());
    case ResultDoc::Kind::integer: return py::int_(d.integer());
    case ResultDoc::Kind::number: return std::isfinite(d.number()) ? py::object(py::float_(d.number())) : py::none();
    case ResultDoc::Kind::string: return py::str(d.text());
    case ResultDoc::Kind::array: {
      py::list l;
      for (const ResultDoc& x : d.elements()) l.append(to_python(x));
      return l;
    }
    case ResultDoc::Kind::object: break;
  }
  py::dict o;
  for (const auto& [k, v] : d.members()) o[py::str(k)] = to_python(v);
  return o;
}

// summary.json's content as a dict (the same document, without "files").
py::dict summary_dict(const RunSummary& r) { return to_python(run_document(r)); }

// A read-only numpy view of rows x cols doubles owned by `owner`.
py::object view(const py::object& owner, const std::vector<double>& data, long rows, long cols, bool two_d) {
  py::array_t<double> a;
  if (two_d)
    a = py::array_t<double>({rows, cols}, {static_cast<long>(sizeof(double)) * cols, static_cast<long>(sizeof(double))},
                            data.data(), owner);
  else
    a = py::array_t<double>({rows}, {static_cast<long>(sizeof(double))}, data.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

std::shared_ptr<RunData> run(const PyScene& ps, bool force, bool record) {
  auto data = std::make_shared<RunData>();
  SignalCheck signals;
  const Scene scene = ps.scene();  // with the GIL: reads the scene's text
  RunSummary r;
  try {
    py::gil_scoped_release release;
    r = run_in_memory(ps, scene, force, record, *data, signals);
  } catch (const PythonSignal&) {
    throw py::error_already_set();
  }
  data->summary = summary_dict(r);
  return data;
}

// ---------------------------------------------------------------------------------------------
// The constant-speed analyses (analyses/SteadyRun, docs/analyses.md).

// steady_cycle's recorded steps kept in memory: the same RecordRows the CLI's Recorder writes.
class MemoryRecording : public CycleRecording {
 public:
  MemoryRecording(RunData& out, bool keep, const CycleOptions& options)
      : out_(out), keep_(keep), options_(options) {}
  void start(const Scene& scene, const ElasticModel& model) override {
    rows_.emplace(scene, model);
    // Room for the revolution's rows, up to 65536 of them at once (more grow as they come: no
    // scene check bounds steps_per_rev, so no early allocation of its whole size).
    const long rows = steps_per_revolution(scene, options_) / rows_->spec().every + 2;
    start_rows(*rows_, keep_ ? std::min(rows, 65536L) : 0, out_);
  }
  void record(const RigidState& rigid, const Vector& u) override {
    rows_->compute(rigid, u);
    if (keep_) append_rows(*rows_, out_);
  }
  void observe(double t, const Vector& u) override { rows_->observe(t, u); }
  const std::vector<LinkExtremes>& extremes() const override { return rows_->extremes(); }

 private:
  RunData& out_;
  bool keep_;
  CycleOptions options_;
  std::optional<RecordRows> rows_;
};

// summary.json of `flexlink steady` or `modes` as a dict (the same document, no "files").
py::dict cycle_summary_dict(const std::string& scene_file, const CycleSummary& s, const std::string& analysis) {
  return to_python(cycle_document(scene_file, s, analysis));
}

CycleOptions cycle_options(long steps_per_rev, int modes, int angles) {
  CycleOptions o;
  o.steps_per_revolution = steps_per_rev;
  o.modes = modes;
  o.angles = angles;
  return o;
}

// `flexlink steady` in memory: the cycle's rows (record) and summary.json's keys. A resonant speed
// gives no rows and summary["error"] = the reason (the CLI's message without its file part).
std::shared_ptr<RunData> steady(const PyScene& ps, long steps_per_rev, bool record) {
  auto data = std::make_shared<RunData>();
  SignalCheck signals;
  const Scene scene = ps.scene();
  CycleSummary s;
  try {
    py::gil_scoped_release release;
    CycleOptions options = cycle_options(steps_per_rev, 3, 72);
    options.between_steps = [&signals] { signals(); };
    MemoryRecording recording(*data, record, options);
    s = steady_cycle(scene, options, recording);
    for (const double t : data->time) data->crank_deg.push_back(crank_deg(s.theta0, s.omega, t));
  } catch (const PythonSignal&) {
    throw py::error_already_set();
  }
  data->summary = cycle_summary_dict(ps.file(), s, "steady");
  if (s.verdict == "resonant") data->summary["error"] = resonance_message(s.omega);
  return data;
}

// A table of doubles (row-major, rows x names) as a numpy array it owns; NaN marks a missing value.
py::array_t<double> table(const std::vector<double>& values, std::size_t columns) {
  const auto rows = static_cast<py::ssize_t>(columns ? values.size() / columns : 0);
  py::array_t<double> a({rows, static_cast<py::ssize_t>(columns)});
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

// `flexlink fatigue` in memory (analyses/Fatigue): {"summary": summary.json's keys (None for a value
// that is not finite, as null there), "points": fatigue.csv's columns as lists (inf: infinite life
// or no alternating stress)}.
py::dict fatigue(const PyScene& ps, long steps_per_rev) {
  SignalCheck signals;
  const Scene scene = ps.scene();
  FatigueSummary f;
  try {
    py::gil_scoped_release release;
    CycleOptions options = cycle_options(steps_per_rev, 3, 72);
    options.between_steps = [&signals] { signals(); };
    f = fatigue_cycle(scene, options);
  } catch (const PythonSignal&) {
    throw py::error_already_set();
  }
  auto value = [](double x) -> py::object { return std::isfinite(x) ? py::object(py::float_(x)) : py::none(); };
  py::dict summary;
  summary["analysis"] = "fatigue";
  summary["scene"] = ps.file();
  summary["omega"] = f.cycle.omega;
  summary["rpm"] = f.cycle.omega * 30 / 3.14159265358979323846;
  summary["period"] = f.cycle.period;
  summary["steps_per_revolution"] = f.cycle.steps;
  summary["rho"] = f.cycle.rho;
  summary["verdict"] = f.cycle.verdict;
  summary["residual"] = f.cycle.residual;
  summary["mean_stress"] = f.mean_stress;
  py::dict links;
  for (const LinkFatigue& l : f.links) {
    py::dict x;
    if (!l.assessed) {
      x["assessed"] = false;
    } else {
      x["verdict"] = l.verdict;
      x["rho"] = l.rho;
      x["endurance_limit"] = l.endurance_limit;
      x["ultimate_strength"] = value(l.ultimate_strength > 0 ? l.ultimate_strength : NAN);
      x["yield_strength"] = value(l.yield_strength > 0 ? l.yield_strength : NAN);
      if (!l.has_life) {
        x["life"] = py::none();
        x["no_life"] = no_life_reason(l);
      } else {
        x["min_safety_factor"] = value(l.min_safety_factor);
        x["critical_point"] = l.critical_point;
        x["critical_fibre"] = l.critical_top ? "top" : "bottom";
        x["critical_x"] = l.critical_x;
        x["critical_mean"] = l.critical_mean;
        x["critical_range"] = l.critical_range;
        x["damage_per_revolution"] = l.damage_per_revolution;
        x["life_point"] = l.life_point;
        x["life_fibre"] = l.life_top ? "top" : "bottom";
        x["infinite_life"] = !std::isfinite(l.life_revolutions);
        x["life_revolutions"] = value(l.life_revolutions);
        x["life_hours"] = value(l.life_hours);
        x["max_abs_stress"] = l.max_abs_stress;
        x["yield_safety_factor"] = value(l.yield_strength > 0 ? l.yield_safety_factor : NAN);
      }
    }
    links[py::str(l.name)] = x;
  }
  summary["links"] = links;
  py::list link, point, fibre;
  std::vector<double> columns[10];
  for (const FatiguePoint& p : f.points) {
    link.append(f.links[p.link].name);
    point.append(p.point);
    fibre.append(p.top ? "top" : "bottom");
    const double row[10] = {p.x, p.mean, p.range, p.max, p.min, static_cast<double>(p.cycles), p.damage,
                            p.safety_factor, p.life, p.life * f.cycle.period / 3600};
    for (int j = 0; j < 10; ++j) columns[j].push_back(row[j]);
  }
  py::dict points;
  points["link"] = link;
  points["point"] = point;
  const char* names[10] = {"x", "mean", "range", "max", "min", "cycles", "damage_per_revolution", "safety_factor",
                           "life_revolutions", "life_hours"};
  for (int j = 0; j < 10; ++j) {
    if (j == 1) points["fibre"] = fibre;
    points[names[j]] = py::cast(columns[j]);
  }
  py::dict d;
  d["summary"] = summary;
  d["points"] = points;
  return d;
}

// `flexlink modes` in memory: modes.csv's columns and rows (NaN where the CSV has an empty field)
// and summary.json's keys.
py::dict modes(const PyScene& ps, int modes, int angles) {
  const Scene scene = ps.scene();
  CycleSummary s;
  ModesTable t;
  CycleOptions o = cycle_options(0, modes, angles);
  // The frequencies' estimated errors, as the CLI's: the scene at 2 and 4 times its points.
  o.refined = [&ps, &scene](int factor) { return ps.scene_with(refined_overrides(scene, factor)); };
  {
    py::gil_scoped_release release;
    s = modes_cycle(scene, o, t);
  }
  std::vector<std::string> names{"crank_deg", "t"};
  for (const ModeSet& set : s.modes)
    for (std::size_t i = 0; i < set.omega_min.size(); ++i) names.push_back(fmt::format("{}.omega{}", set.name, i + 1));
  std::vector<double> values;
  for (std::size_t j = 0; j < t.t.size(); ++j) {
    values.push_back(t.theta_deg[j]);
    values.push_back(t.t[j]);
    for (std::size_t k = 0; k < s.modes.size(); ++k)
      for (std::size_t i = 0; i < s.modes[k].omega_min.size(); ++i)
        values.push_back(i < t.omega[j][k].size() ? t.omega[j][k][i] : NAN);
  }
  py::dict d;
  d["columns"] = names;
  d["values"] = table(values, names.size());
  d["summary"] = cycle_summary_dict(ps.file(), s, "modes");
  return d;
}

// `flexlink sweep` in memory: sweep.csv's numeric columns (NaN where the CSV has an empty field),
// its verdict column apart, and the threads used. Ctrl-C in the main thread stops the sweep after
// a whole step of the calling thread's speed (the other threads finish theirs).
py::dict sweep(const PyScene& ps, const std::vector<double>& speeds, int jobs, long steps_per_rev, int modes, int angles) {
  if (speeds.empty()) throw py::value_error("speeds must be a non-empty list of crank speeds (rad/s)");
  SignalCheck signals;
  const Scene first = ps.scene();
  SweepOptions o;
  o.speeds = speeds;
  o.jobs = jobs;
  o.cycle = cycle_options(steps_per_rev, modes, angles);
  o.cycle.between_steps = [&signals] { signals(); };  // only the calling thread looks
  std::vector<CycleSummary> results;
  try {
    py::gil_scoped_release release;
    constant_speed(first);  // refuses another drive law before any work
    results = sweep_cycles(
        [&ps, &first](double omega) { return ps.scene_with(at_speed(first, omega)); }, o,
        [&signals](int, int) { signals(); });
  } catch (const PythonSignal&) {
    throw py::error_already_set();
  }
  // The columns of sweep.csv (analyses/SteadyRun.cpp, sweep_scene), verdict apart.
  std::vector<std::string> names{"omega", "rpm", "rho", "rho_estimated_error", "steps_per_revolution"};
  const std::vector<SweepColumn> columns = sweep_columns(results.front());
  for (const SweepColumn& c : columns) names.push_back(c.name);
  std::vector<double> values;
  std::vector<std::string> verdicts;
  for (const CycleSummary& r : results) {
    values.push_back(r.omega);
    values.push_back(rpm_of(r.omega));
    values.push_back(r.rho);
    values.push_back(r.rho_estimated_error);  // analyses/Accuracy
    values.push_back(static_cast<double>(r.steps));
    verdicts.push_back(r.verdict);
    for (const SweepColumn& c : columns) values.push_back(c.value(r));
  }
  py::dict d;
  d["columns"] = names;
  d["values"] = table(values, names.size());
  d["verdict"] = verdicts;
  d["jobs"] = sweep_jobs(static_cast<int>(speeds.size()), jobs);
  return d;
}

// `flexlink validate`: the checks of load(), then the whole rigid motion at every step (and between
// the steps), then the explicit step against its stable limit.
void validate(const PyScene& ps) {
  SignalCheck signals;
  const Scene scene = ps.scene();
  try {
    py::gil_scoped_release release;
    Model model = build_model(scene);
    check_outputs(scene, *model.system);  // as the CLI's validate
    const double dt = scene.dt();
    MotionWatch toggles(*model.mechanism);  // toggles between the steps too, as the CLI's validate
    for (long n = 0; n <= scene.steps; ++n) {
      if (n % 1024 == 0) signals();
      model.system->set_time(dt * static_cast<double>(n));
      toggles.observe(model.system->rigid());
    }
    require_stable_step(scene, model);  // as the CLI's validate without --force
  } catch (const PythonSignal&) {
    throw py::error_already_set();
  }
}

PyObject* new_exception(const char* name, py::tuple bases, const char* doc) {
  PyObject* type = PyErr_NewExceptionWithDoc(name, doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  return type;
}

}  // namespace
}  // namespace flexlink

PYBIND11_MODULE(_flexlink, m) {
  using namespace flexlink;
  m.doc() = "flexlink's compiled core; use the flexlink package (docs/python.md)";
  m.attr("__version__") = FLEXLINK_VERSION;

  g_error = new_exception("flexlink.Error", py::make_tuple(py::handle(PyExc_RuntimeError)),
                          "Every error flexlink raises on purpose.");
  g_scene_error = new_exception("flexlink.SceneError",
                                py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError)),
                                "Bad input: the text is the CLI's message, starting with file:line:col, "
                                "the file, or '--set key'.");
  g_kinematics_error = new_exception("flexlink.KinematicsError", py::make_tuple(py::handle(g_scene_error)),
                                     "The linkage cannot make the scene's motion (cannot assemble, toggle).");
  g_numerical_error = new_exception("flexlink.NumericalError", py::make_tuple(py::handle(g_error)),
                                    "The numerical solution broke down (the text names the step and time).");
  m.attr("Error") = py::handle(g_error);
  m.attr("SceneError") = py::handle(g_scene_error);
  m.attr("KinematicsError") = py::handle(g_kinematics_error);
  m.attr("NumericalError") = py::handle(g_numerical_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(g_scene_error, e.what());
    } catch (const KinematicsError& e) {
      PyErr_SetString(g_kinematics_error, e.what());
    } catch (const NumericalError& e) {
      PyErr_SetString(g_numerical_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });

  py::class_<PyScene>(m, "Scene")
      .def_static("load", &PyScene::from_file, py::arg("path"))
      .def_static("from_dict", &PyScene::from_dict, py::arg("scene"), py::arg("name") = "<dict>")
      .def("set_overrides", &PyScene::set, py::arg("overrides"))
      .def_static("override_text", [](const std::string& key, const py::object& value) { return override_text(key, value); })
      .def("validate", &validate)
      .def_property_readonly("file", &PyScene::file)
      .def_property_readonly("text", &PyScene::text)
      .def_property_readonly("overrides", &PyScene::overrides)
      .def_property_readonly("steps", [](const PyScene& s) { return s.scene().steps; })
      .def_property_readonly("t_end", [](const PyScene& s) { return s.scene().t_end; })
      .def("copy", [](const PyScene& s) { return PyScene(s); })
      .def(py::pickle(
          [](const PyScene& s) { return py::make_tuple(s.file(), s.text(), s.positions(), s.overrides()); },
          [](const py::tuple& t) {
            return PyScene(t[0].cast<std::string>(), t[1].cast<std::string>(), t[2].cast<bool>(),
                           t[3].cast<std::vector<std::string>>());
          }));

  py::class_<RunData, std::shared_ptr<RunData>>(m, "RunData")
      .def_readonly("rows", &RunData::rows)
      .def_readonly("summary", &RunData::summary)
      .def_property_readonly("columns",
                             [](const RunData& d) {
                               py::dict c;
                               if (d.has_deflection) c["deflection"] = d.field_columns;
                               if (d.has_moment) c["moment"] = d.field_columns;
                               if (d.has_stress) c["stress"] = d.stress_columns;
                               if (d.has_reactions) c["reactions"] = d.reaction_columns;
                               if (d.has_loads) c["loads"] = d.load_columns;
                               return c;
                             })
      .def_property_readonly("arrays", [](const py::object& self) {
        const RunData& d = self.cast<const RunData&>();
        py::dict a;
        a["time"] = view(self, d.time, d.rows, 1, false);
        if (!d.crank_deg.empty()) a["crank_deg"] = view(self, d.crank_deg, d.rows, 1, false);
        if (d.has_deflection) a["deflection"] = view(self, d.deflection, d.rows, static_cast<long>(d.field_columns.size()), true);
        if (d.has_moment) a["moment"] = view(self, d.moment, d.rows, static_cast<long>(d.field_columns.size()), true);
        if (d.has_stress) a["stress"] = view(self, d.stress, d.rows, static_cast<long>(d.stress_columns.size()), true);
        if (d.has_reactions)
          a["reactions"] = view(self, d.reactions, d.rows, static_cast<long>(d.reaction_columns.size()), true);
        if (d.has_loads) a["loads"] = view(self, d.loads, d.rows, static_cast<long>(d.load_columns.size()), true);
        return a;
      });

  m.def("run", &run, py::arg("scene"), py::arg("force") = false, py::arg("record") = true);
  m.def("steady", &steady, py::arg("scene"), py::arg("steps_per_rev") = 0, py::arg("record") = true);
  m.def("fatigue", &fatigue, py::arg("scene"), py::arg("steps_per_rev") = 0);
  m.def("modes", &modes, py::arg("scene"), py::arg("modes") = 3, py::arg("angles") = 72);
  m.def("sweep", &sweep, py::arg("scene"), py::arg("speeds"), py::arg("jobs") = 0, py::arg("steps_per_rev") = 0,
        py::arg("modes") = 3, py::arg("angles") = 72);
  m.def("speed_range", &parse_speed_range, py::arg("text"));
}

#include "output/Recorder.hpp"
#include "output/CsvField.hpp"
#include "output/Fields.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <cstdlib>
#include <iterator>

#include "core/Error.hpp"

namespace flexlink {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(const fs::path& dir, const std::string& name)
    : final_(dir / name), partial_(dir / fmt::format(".{}.{}.partial", name, static_cast<long>(::getpid()))) {
  file_ = std::fopen(partial_.c_str(), "wbx");  // x: never truncate a file another process writes
  if (!file_) throw Error(fmt::format("{}: cannot write: {}", final_.string(), std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  std::error_code ec;
  if (!partial_.empty()) fs::remove(partial_, ec);
}

void AtomicFile::fail(const char* what, int err) {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::error_code ec;
  fs::remove(partial_, ec);
  partial_.clear();
  throw Error(fmt::format("{}: {}: {}", final_.string(), what, std::strerror(err)));
}

void AtomicFile::write_out() {
  if (buffer_.size() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    fail("write failed", errno);
  bytes_ += buffer_.size();
  lines_ += static_cast<std::size_t>(std::count(buffer_.begin(), buffer_.end(), '\n'));
  buffer_.clear();
}

void AtomicFile::flush_if_large() {
  if (buffer_.size() > (1u << 20)) write_out();
}

void AtomicFile::commit() {
  write_out();
  // fflush and fsync surface a full disk here (a delayed allocation fails only then), fclose last.
  if (std::fflush(file_) != 0) fail("write failed", errno);
  if (::fsync(::fileno(file_)) != 0 && errno != EINVAL) fail("write failed", errno);
  const int closed = std::fclose(file_);
  const int err = errno;
  file_ = nullptr;
  if (closed != 0) fail("write failed", err);
  std::error_code ec;
  fs::rename(partial_, final_, ec);
  if (ec) {
    const std::string reason = ec.message();
    fs::remove(partial_, ec);
    partial_.clear();
    throw Error(fmt::format("{}: cannot move the finished file into place: {}", final_.string(), reason));
  }
  partial_.clear();
}

namespace {
void header(fmt::memory_buffer& b, const std::vector<std::string>& columns) {
  fmt::format_to(std::back_inserter(b), "t");
  for (const auto& c : columns) fmt::format_to(std::back_inserter(b), ",{}", csv_field(c));  // names may hold commas
  b.push_back('\n');
}
// The shortest text that reads back as exactly x (0.1, not 0.10000000000000001); -0 as 0. A
// non-finite value never reaches a file: the run's checks stop it first, this is the last guard.
inline void number_text(fmt::memory_buffer& b, double x) {
  if (!std::isfinite(x)) throw NumericalError(fmt::format("a non-finite value ({}) was about to be written", x));
  fmt::format_to(std::back_inserter(b), "{}", x == 0 ? 0.0 : x);
}
inline void number(fmt::memory_buffer& b, double x) {
  b.push_back(',');
  number_text(b, x);
}

const fs::path& checked_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
  return dir;
}
}  // namespace

RecordRows::RecordRows(const Scene& scene, const ElasticModel& model)
    : model_(model), spec_(scene.output), extremes_(scene, model) {
  const int links = model.element_count();
  values_.resize(links);
  select_columns(scene.output);
  for (const Column& c : columns_)
    if (model.element(c.link).output_fields() & kStress) stress_columns_.push_back(c);
  if (spec_.stress && stress_columns_.empty())
    throw InputError(scene.file, "output.fields asks for stress, but no selected link's section gives the "
                                 "outer-fibre distance (section.fibre_distance, or a circle/rectangle section)");
  std::vector<bool> selected(links, false);
  for (const Column& c : columns_) selected[c.link] = true;
  fields_.assign(links, 0u);
  for (int k = 0; k < links; ++k) {
    const unsigned has = model.element(k).output_fields();
    const LinkElement& e = model.element(k);
    const unsigned moment = reports_moment(spec_, e) ? kMoment : 0u, stress = reports_stress(spec_, e) ? kStress : 0u;
    // The rows: the selected links' fields (the extremes are every link's, whatever is written).
    if (selected[k]) fields_[k] = (has & kDeflection) | moment | stress;
  }
  select_extra_columns(scene);
  if (spec_.deflection) deflection_.resize(columns_.size());
  if (spec_.moment) moment_.resize(columns_.size());
  if (spec_.stress) stress_.resize(stress_columns_.size());
  if (spec_.reactions) reactions_.resize(1 + 2 * model.mechanism().hinge_names().size());
  if (spec_.reactions && model.mechanism().loads()) loads_.resize(load_columns().size());
}

std::vector<std::string> RecordRows::names(const std::vector<Column>& columns) const {
  std::vector<std::string> out;
  for (const Column& c : columns) out.push_back(fmt::format("{}.{}", model_.element(c.link).name(), c.station + 1));
  return out;
}

void RecordRows::select_extra_columns(const Scene& scene) {
  const OutputSpec& o = scene.output;
  const bool asked[kExtraRows] = {o.slope, o.axial, o.axial_stress, o.combined, o.combined};
  const unsigned field[kExtraRows] = {kSlope, kAxialForce, kAxialStress, kCombinedStress, kCombinedStress};
  const char* key[kExtraRows] = {"slope", "axial", "axial_stress", "combined", "combined"};
  const char* needs[kExtraRows] = {"", "", " (it needs the section's area)", " (it needs the section's area and fibre distance)", ""};
  auto fail = [&](const std::string& msg) {
    if (o.fields) o.fields->fail(msg);
    throw InputError(scene.file, msg);
  };
  for (int x = 0; x < kExtraRows; ++x) {
    ExtraRow& r = extra_[x];
    r.field = field[x];
    if (!asked[x]) continue;
    for (const Column& c : columns_)
      if (model_.element(c.link).output_fields() & r.field) r.columns.push_back(c);
    if (r.columns.empty() && x != kStressMinRow)
      fail(fmt::format("output.fields asks for {}, but no selected link gives it{}", key[x], needs[x]));
    r.row.resize(r.columns.size());
    for (const Column& c : r.columns) fields_[c.link] |= r.field;
  }
  if (!o.hinges) return;
  // Every joint of the topology whose translation is a DOF of one of its links (probed with zero DOFs).
  const MechanismTopology top = model_.mechanism().topology();
  auto carries = [&](const LinkEnd& at) {
    const LinkElement& e = model_.element(at.link);
    Eigen::Vector2d d;
    return e.dofs() > 0 && e.hinge_displacement(Eigen::VectorXd::Zero(e.dofs()), at.end, d);
  };
  auto fallback = [&](const LinkEnd& at) { return model_.element(at.link).name() + (at.end == 0 ? ".start" : ".end"); };
  for (std::size_t j = 0; j < top.revolute.size(); ++j) {
    const auto& [a, b] = top.revolute[j];
    const std::string name = j < top.revolute_names.size() ? top.revolute_names[j] : fallback(a);
    if (carries(a)) hinge_columns_.push_back({name, a.link, a.end});
    else if (carries(b)) hinge_columns_.push_back({name, b.link, b.end});
  }
  for (const auto& sl : top.slides)
    if (carries(sl.at)) hinge_columns_.push_back({sl.name.empty() ? fallback(sl.at) : sl.name, sl.at.link, sl.at.end});
  if (hinge_columns_.empty())
    fail("output.fields asks for hinges, but no hinge of this model moves elastically (only element: hermite_fe "
         "links share or slide their hinge translations; lumped_fd links are pinned in their chord frames)");
  hinges_.resize(2 * hinge_columns_.size());
}

const char* RecordRows::extra_file(int which) {
  static const char* files[kExtraRows] = {"slope.csv", "axial.csv", "axial_stress.csv", "stress_max.csv", "stress_min.csv"};
  return files[which];
}

bool RecordRows::extra_asked(int which) const { return !extra_[which].row.empty() || !extra_[which].columns.empty(); }

std::vector<std::string> RecordRows::extra_columns(int which) const { return names(extra_[which].columns); }

std::vector<std::string> RecordRows::hinge_columns() const {
  std::vector<std::string> out;
  for (const HingeColumn& h : hinge_columns_) out.push_back(h.name + ".x"), out.push_back(h.name + ".y");
  return out;
}

std::vector<std::string> RecordRows::field_columns() const { return names(columns_); }
std::vector<std::string> RecordRows::stress_columns() const { return names(stress_columns_); }
std::vector<std::string> RecordRows::reaction_columns() const {
  std::vector<std::string> out{"T"};
  for (const auto& h : model_.mechanism().hinge_names()) out.push_back(h + ".x"), out.push_back(h + ".y");
  return out;
}

std::vector<std::string> RecordRows::load_columns() const {
  const LoadSet* set = model_.mechanism().loads();
  if (!set) return {};
  std::vector<std::string> out{"T", "T_inertia", "T_loads", "T_springs"};
  for (const ProcessLoad& l : set->loads()) {
    if (l.torque) out.push_back(l.name + ".torque");
    else out.push_back(l.name + ".x"), out.push_back(l.name + ".y");
  }
  for (const SpringDamper& s : set->springs()) out.push_back(s.name + ".length"), out.push_back(s.name + ".tension");
  out.push_back("V_springs");
  return out;
}

void RecordRows::observe(double t, const Vector& u) { extremes_.observe(t, u); }

void RecordRows::compute(const RigidState& rigid, const Vector& u) {
  t_ = rigid.t;
  const int links = model_.element_count();
  for (int k = 0; k < links; ++k) {
    if (!fields_[k]) continue;
    const LinkElement& e = model_.element(k);
    model_.local_values(k, u, local_);
    StationOutput& out = values_[k];
    e.output(local_, fields_[k], out);
  }
  // -0 is kept as 0 in the rows, so the in-memory rows equal what the CSV files read back as.
  auto z = [](double x) { return x == 0 ? 0.0 : x; };
  for (std::size_t i = 0; i < deflection_.size(); ++i)
    deflection_[i] = z(values_[columns_[i].link].deflection[columns_[i].station]);
  for (std::size_t i = 0; i < moment_.size(); ++i) moment_[i] = z(values_[columns_[i].link].moment[columns_[i].station]);
  for (std::size_t i = 0; i < stress_.size(); ++i)
    stress_[i] = z(values_[stress_columns_[i].link].stress[stress_columns_[i].station]);
  for (int x = 0; x < kExtraRows; ++x) {
    ExtraRow& r = extra_[x];
    for (std::size_t i = 0; i < r.row.size(); ++i) {
      const StationOutput& v = values_[r.columns[i].link];
      const Eigen::VectorXd& f = x == kSlopeRow ? v.slope : x == kAxialRow ? v.axial_force
                                 : x == kAxialStressRow ? v.axial_stress : x == kStressMaxRow ? v.stress_max : v.stress_min;
      r.row[i] = z(f[r.columns[i].station]);
    }
  }
  for (std::size_t h = 0; h < hinge_columns_.size(); ++h) {
    model_.local_values(hinge_columns_[h].link, u, local_);
    model_.element(hinge_columns_[h].link).hinge_displacement(local_, hinge_columns_[h].end, hinge_);
    hinges_[2 * h] = z(hinge_.x()), hinges_[2 * h + 1] = z(hinge_.y());
  }
  if (!reactions_.empty()) {
    reactions_[0] = z(rigid.drive_torque);
    std::size_t i = 1;
    for (const auto& f : rigid.hinge_force) reactions_[i++] = z(f.x()), reactions_[i++] = z(f.y());
  }
  if (!loads_.empty()) {
    const AppliedLoads& a = rigid.applied;
    std::size_t i = 0;
    for (const double x : {rigid.drive_torque, a.torque_inertia, a.torque_loads, a.torque_springs}) loads_[i++] = z(x);
    for (const double x : a.load_values) loads_[i++] = z(x);
    for (std::size_t s = 0; s < a.spring_length.size(); ++s)
      loads_[i++] = z(a.spring_length[s]), loads_[i++] = z(a.spring_tension[s]);
    loads_[i++] = z(a.spring_energy);
  }
}

Recorder::Recorder(const Scene& scene, const ElasticModel& model, const fs::path& dir)
    : dir_(checked_directory(dir)), rows_(scene, model) {
  auto open = [&](const char* name, const std::vector<std::string>& columns) {
    files_.push_back(std::make_unique<AtomicFile>(dir_, name));
    header(files_.back()->buffer(), columns);
    return files_.back().get();
  };
  const OutputSpec& spec = rows_.spec();
  if (spec.deflection) deflection_ = open("deflection.csv", rows_.field_columns());
  if (spec.moment) moment_ = open("moment.csv", rows_.field_columns());
  if (spec.stress) stress_ = open("stress.csv", rows_.stress_columns());
  if (spec.reactions) reactions_ = open("reactions.csv", rows_.reaction_columns());
  if (!rows_.loads().empty()) loads_ = open("loads.csv", rows_.load_columns());
  for (int x = 0; x < RecordRows::kExtraRows; ++x)
    if (rows_.extra_asked(x)) extra_[x] = open(RecordRows::extra_file(x), rows_.extra_columns(x));
  if (spec.hinges) hinges_ = open("hinges.csv", rows_.hinge_columns());
}

void Recorder::record(const RigidState& rigid, const Vector& u) {
  rows_.compute(rigid, u);
  auto row = [&](AtomicFile* f, const std::vector<double>& values) {
    if (!f) return;
    auto& b = f->buffer();
    number_text(b, rows_.t());
    for (const double x : values) number(b, x);
    b.push_back('\n');
    f->flush_if_large();
  };
  row(deflection_, rows_.deflection());
  row(moment_, rows_.moment());
  row(stress_, rows_.stress());
  row(reactions_, rows_.reactions());
  row(loads_, rows_.loads());
  for (int x = 0; x < RecordRows::kExtraRows; ++x) row(extra_[x], rows_.extra(x));
  row(hinges_, rows_.hinges());
}

void RecordRows::select_columns(const OutputSpec& spec) {
  const ElasticModel& m = model_;
  std::vector<std::string> names;
  for (int k = 0; k < m.element_count(); ++k) names.push_back(m.element(k).name());
  auto link_of = [&](const SceneNode& node, const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      std::string msg = "no link named '" + name + "'";
      const std::string near = closest_match(name, names);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      node.fail(msg);
    }
    return static_cast<int>(it - names.begin());
  };
  if (spec.points) {
    if (spec.links) spec.links->fail("give output.links or output.points, not both");
    for (const SceneNode& item : spec.points->items()) {
      const std::string text = item.text();
      const auto dot = text.rfind('.');
      if (dot == std::string::npos) item.fail("expected link.point, e.g. coupler.7");
      const int k = link_of(item, text.substr(0, dot));
      char* end = nullptr;
      const long p = std::strtol(text.c_str() + dot + 1, &end, 10);
      if (*end != '\0' || p < 1 || p > m.element(k).station_count())
        item.fail(fmt::format("the {} has points 1 to {}", names[k], m.element(k).station_count()));
      columns_.push_back({k, static_cast<int>(p) - 1});
    }
    return;
  }
  std::vector<bool> chosen(m.element_count(), !spec.links);
  if (spec.links)
    for (const SceneNode& item : spec.links->items()) chosen[link_of(item, item.text())] = true;
  for (int k = 0; k < m.element_count(); ++k)
    for (int p = 0; chosen[k] && p < m.element(k).station_count(); ++p) columns_.push_back({k, p});
}

void Recorder::commit() {
  for (auto& f : files_) f->commit();
}

std::vector<std::string> Recorder::files() const {
  std::vector<std::string> out;
  for (const auto& f : files_) out.push_back(f->path().string());
  return out;
}

}  // namespace flexlink

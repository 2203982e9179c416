#include "output/Recorder.hpp"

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
void header(fmt::memory_buffer& b, const Mechanism& m, const std::vector<int>& columns) {
  fmt::format_to(std::back_inserter(b), "t");
  for (int dof : columns)
    for (int k = 0; k < m.link_count(); ++k)
      if (dof >= m.offset(k) && dof < m.offset(k + 1))
        fmt::format_to(std::back_inserter(b), ",{}.{}", m.element(k).name(), dof - m.offset(k) + 1);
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
}  // namespace

Recorder::Recorder(const Scene& scene, const Mechanism& mechanism, const fs::path& dir)
    : mechanism_(mechanism), spec_(scene.output) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
  const int links = mechanism.link_count();
  extremes_.resize(links);
  for (int k = 0; k < links; ++k) {
    extremes_[k].name = mechanism.element(k).name();
    extremes_[k].rigid = mechanism.element(k).dofs() == 0;
    fibre_.push_back(mechanism.element(k).stress_per_moment());
  }
  select_columns(scene.output);
  for (int dof : columns_)
    if (fibre_[column_link_[dof]] > 0) stress_columns_.push_back(dof);
  if (spec_.stress && stress_columns_.empty())
    throw InputError(scene.file, "output.fields asks for stress, but no selected link's section gives the "
                                 "outer-fibre distance (section.fibre_distance, or a circle/rectangle section)");
  need_moment_ = spec_.moment || spec_.stress;
  moment_link_.assign(links, false);
  for (int dof : columns_) moment_link_[column_link_[dof]] = need_moment_;
  for (int k = 0; k < links; ++k) extremes_[k].has_moment = moment_link_[k];
  for (int k = 0; k < links; ++k) extremes_[k].has_stress = moment_link_[k] && spec_.stress && fibre_[k] > 0;
  auto open = [&](const char* name) {
    files_.push_back(std::make_unique<AtomicFile>(dir, name));
    return files_.back().get();
  };
  if (spec_.deflection) header((deflection_ = open("deflection.csv"))->buffer(), mechanism, columns_);
  if (spec_.moment) header((moment_ = open("moment.csv"))->buffer(), mechanism, columns_);
  if (spec_.stress) header((stress_ = open("stress.csv"))->buffer(), mechanism, stress_columns_);
  if (spec_.reactions) {
    reactions_ = open("reactions.csv");
    auto& b = reactions_->buffer();
    fmt::format_to(std::back_inserter(b), "t,T");
    for (const auto& h : mechanism.hinge_names()) fmt::format_to(std::back_inserter(b), ",{0}.x,{0}.y", h);
    b.push_back('\n');
  }
  moment_values_.resize(mechanism.dofs());
}

void Recorder::record(const RigidState& rigid, const Vector& u) {
  const double t = rigid.t;
  const int links = mechanism_.link_count();
  for (int k = 0; k < links; ++k) {
    const LinkElement& e = mechanism_.element(k);
    const int off = mechanism_.offset(k), n = e.dofs();
    LinkExtremes& x = extremes_[k];
    for (int p = 0; p < n; ++p) {
      const double d = std::abs(u[off + p]);
      if (d > x.max_deflection) x.max_deflection = d, x.max_deflection_point = p + 1, x.max_deflection_t = t;
    }
    if (moment_link_[k]) {
      e.moment(u.segment(off, n), moment_values_.segment(off, n));
      for (int p = 0; p < n; ++p) {
        const double m = std::abs(moment_values_[off + p]);
        x.max_moment = std::max(x.max_moment, m);
        if (x.has_stress) {
          const double s = m * fibre_[k];
          if (s > x.max_stress) x.max_stress = s, x.max_stress_point = p + 1, x.max_stress_t = t;
        }
      }
    }
  }
  auto row = [&](AtomicFile* f, const std::vector<int>& columns, auto value) {
    if (!f) return;
    auto& b = f->buffer();
    number_text(b, t);
    for (int i : columns) number(b, value(i));
    b.push_back('\n');
    f->flush_if_large();
  };
  row(deflection_, columns_, [&](int i) { return u[i]; });
  row(moment_, columns_, [&](int i) { return moment_values_[i]; });
  row(stress_, stress_columns_, [&](int i) { return moment_values_[i] * fibre_[column_link_[i]]; });
  if (reactions_) {
    auto& b = reactions_->buffer();
    number_text(b, t);
    number(b, rigid.drive_torque);
    for (const auto& f : rigid.hinge_force) number(b, f.x()), number(b, f.y());
    b.push_back('\n');
    reactions_->flush_if_large();
  }
}

void Recorder::select_columns(const OutputSpec& spec) {
  const Mechanism& m = mechanism_;
  std::vector<std::string> names;
  for (int k = 0; k < m.link_count(); ++k) {
    names.push_back(m.element(k).name());
    for (int p = 0; p < m.element(k).dofs(); ++p) column_link_.push_back(k);
  }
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
      if (*end != '\0' || p < 1 || p > m.element(k).dofs())
        item.fail(fmt::format("the {} has points 1 to {}", names[k], m.element(k).dofs()));
      columns_.push_back(m.offset(k) + static_cast<int>(p) - 1);
    }
    return;
  }
  std::vector<bool> chosen(m.link_count(), !spec.links);
  if (spec.links)
    for (const SceneNode& item : spec.links->items()) chosen[link_of(item, item.text())] = true;
  for (int k = 0; k < m.link_count(); ++k)
    for (int p = 0; chosen[k] && p < m.element(k).dofs(); ++p) columns_.push_back(m.offset(k) + p);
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

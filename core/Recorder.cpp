#include "core/Recorder.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <iterator>

#include "core/Error.hpp"

namespace flexlink {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(const fs::path& dir, const std::string& name)
    : final_(dir / name), partial_(dir / ("." + name + ".partial")) {
  file_ = std::fopen(partial_.c_str(), "wb");
  if (!file_) throw Error(fmt::format("{}: cannot write: {}", partial_.string(), std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
  if (file_) {
    std::fclose(file_);
    std::error_code ec;
    fs::remove(partial_, ec);
  }
}

void AtomicFile::write_out() {
  if (buffer_.size() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    throw Error(fmt::format("{}: write failed: {}", partial_.string(), std::strerror(errno)));
  buffer_.clear();
}

void AtomicFile::flush_if_large() {
  if (buffer_.size() > (1u << 20)) write_out();
}

void AtomicFile::commit() {
  write_out();
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw Error(fmt::format("{}: write failed", partial_.string()));
  fs::rename(partial_, final_);
}

namespace {
void header(fmt::memory_buffer& b, const Mechanism& m, const std::vector<bool>& include) {
  fmt::format_to(std::back_inserter(b), "t");
  for (int k = 0; k < m.link_count(); ++k)
    if (include[k])
      for (int p = 1; p <= m.element(k).dofs(); ++p)
        fmt::format_to(std::back_inserter(b), ",{}.{}", m.element(k).name(), p);
  b.push_back('\n');
}
inline void number(fmt::memory_buffer& b, double x) { fmt::format_to(std::back_inserter(b), ",{:.17g}", x); }
}  // namespace

Recorder::Recorder(const Scene& scene, const Mechanism& mechanism, const fs::path& dir)
    : mechanism_(mechanism), spec_(scene.output) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw Error(fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
  const int links = mechanism.link_count();
  std::vector<bool> all(links, true), stressed(links, false);
  bool any_stress = false;
  extremes_.resize(links);
  for (int k = 0; k < links; ++k) {
    extremes_[k].name = mechanism.element(k).name();
    fibre_.push_back(mechanism.element(k).stress_per_moment());
    stressed[k] = fibre_[k] > 0;
    extremes_[k].has_stress = stressed[k];
    any_stress = any_stress || stressed[k];
  }
  need_moment_ = spec_.moment || spec_.stress || any_stress;
  auto open = [&](const char* name) {
    files_.push_back(std::make_unique<AtomicFile>(dir, name));
    return files_.back().get();
  };
  if (spec_.deflection) header((deflection_ = open("deflection.csv"))->buffer(), mechanism, all);
  if (spec_.moment) header((moment_ = open("moment.csv"))->buffer(), mechanism, all);
  if (spec_.stress) header((stress_ = open("stress.csv"))->buffer(), mechanism, stressed);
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
    if (need_moment_) {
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
  auto row = [&](AtomicFile* f, auto value, bool only_stressed) {
    if (!f) return;
    auto& b = f->buffer();
    fmt::format_to(std::back_inserter(b), "{:.17g}", t);
    for (int k = 0; k < links; ++k) {
      if (only_stressed && fibre_[k] <= 0) continue;
      const int off = mechanism_.offset(k);
      for (int p = 0; p < mechanism_.element(k).dofs(); ++p) number(b, value(k, off + p));
    }
    b.push_back('\n');
    f->flush_if_large();
  };
  row(deflection_, [&](int, int i) { return u[i]; }, false);
  row(moment_, [&](int, int i) { return moment_values_[i]; }, false);
  row(stress_, [&](int k, int i) { return moment_values_[i] * fibre_[k]; }, true);
  if (reactions_) {
    auto& b = reactions_->buffer();
    fmt::format_to(std::back_inserter(b), "{:.17g}", t);
    number(b, rigid.drive_torque);
    for (const auto& f : rigid.hinge_force) number(b, f.x()), number(b, f.y());
    b.push_back('\n');
    reactions_->flush_if_large();
  }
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

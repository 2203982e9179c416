#pragma once
// Helpers shared by the mechanism tests: scenes from inline YAML, rigid kinetic energy of a link.
#include <Eigen/Core>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <unistd.h>

#include "core/Scene.hpp"
#include "core/SceneReader.hpp"
#include "elements/LinkElement.hpp"
#include "mechanisms/Mechanism.hpp"

namespace flexlink::testkit {

// A SceneNode for an inline YAML map, reported as "inline.yaml:line:col".
inline SceneNode yaml_node(const std::string& text, const std::string& path = "mechanism") {
  auto source = std::make_shared<SceneSource>();
  source->file = "inline.yaml";
  return SceneNode(YAML::Load(text), source, path);
}

// A scene file in the temporary directory, removed when this object goes.
struct TempFile {
  std::filesystem::path path;
  explicit TempFile(std::filesystem::path p) : path(std::move(p)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  std::string string() const { return path.string(); }
  std::filesystem::path stem() const { return path.stem(); }
};

// Writes the text to a fresh file in the temporary directory.
inline TempFile write_temp(const std::string& text, const std::string& stem) {
  static std::atomic<int> counter{0};
  const auto path = std::filesystem::temp_directory_path() /
                    (stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".yaml");
  std::ofstream(path) << text;
  return TempFile(path);
}

// Rigid kinetic energy of a link's mass distribution: point x along the chord moves with
// R' + x omega e_y, so KE = m |R'|^2 / 2 + S1 omega (R' . e_y) + S2 omega^2 / 2.
inline double kinetic_energy(const LinkElement& e, double theta, double omega, const Eigen::Vector2d& origin_vel) {
  const Eigen::Vector2d ey(-std::sin(theta), std::cos(theta));
  return 0.5 * e.mass() * origin_vel.squaredNorm() + e.first_moment() * omega * origin_vel.dot(ey) +
         0.5 * e.second_moment() * omega * omega;
}

// A mechanism built by its YAML adapter, with its elements: get() is the mechanism.
template <class M>
struct Built {
  MechanismParts parts;
  const M& get() const { return static_cast<const M&>(*parts.mechanism); }
  const M* operator->() const { return &get(); }
  const LinkElement& element(int k) const { return *parts.elements[k]; }
};

inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
inline Eigen::Vector2d unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

}  // namespace flexlink::testkit

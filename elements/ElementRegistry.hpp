#pragma once
// Element kind -> LinkElement, built from a link's plain values (LinkSpec). Like integrators() and
// mechanisms(), built once from an explicit list and immutable afterwards; unlike them it needs no
// YAML node (elements never see YAML), so it lives here rather than on core/Registry.
//   lumped_fd         LumpedFdLink, the production load form
//   lumped_fd_moment  LumpedFdMomentLink, the seed's moment form (reference)
//   rigid             RigidLink, no elastic DOFs
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/LinkSpec.hpp"
#include "elements/LinkElement.hpp"

namespace flexlink {

class ElementRegistry {
 public:
  using Factory = std::function<std::unique_ptr<LinkElement>(const LinkSpec&)>;
  void add(const std::string& key, std::string help, Factory make);
  std::vector<std::string> keys() const;
  const std::string& help(const std::string& key) const { return entries_.at(key).help; }
  bool contains(const std::string& key) const { return entries_.count(key) != 0; }
  // Throws Error "unknown element kind '...'; valid: ..." (with spec.where) for an unknown key.
  std::unique_ptr<LinkElement> make(const std::string& key, const LinkSpec& spec) const;

 private:
  struct Entry {
    std::string help;
    Factory make;
  };
  std::map<std::string, Entry> entries_;
};

const ElementRegistry& elements();

// The element kind a link gets today: "rigid" when spec.rigid, else the lumped_fd link in the model
// form ("load" -> lumped_fd, "moment" -> lumped_fd_moment).
std::string element_kind(const LinkSpec& spec, const std::string& form);
// elements().make(element_kind(spec, form), spec): every mechanism adapter builds its links this way,
// so `rigid: true` works everywhere.
std::unique_ptr<LinkElement> make_link_element(const LinkSpec& spec, const std::string& form);

}  // namespace flexlink

#include "elements/ElementRegistry.hpp"

#include "core/Error.hpp"
#include "elements/LumpedFdLink.hpp"
#include "elements/RigidLink.hpp"

namespace flexlink {

void ElementRegistry::add(const std::string& key, std::string help, Factory make) {
  entries_.emplace(key, Entry{std::move(help), std::move(make)});
}

std::vector<std::string> ElementRegistry::keys() const {
  std::vector<std::string> out;
  for (const auto& [k, e] : entries_) out.push_back(k);
  return out;
}

std::unique_ptr<LinkElement> ElementRegistry::make(const std::string& key, const LinkSpec& spec) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) {
    std::string valid;
    for (const auto& k : keys()) valid += (valid.empty() ? "" : ", ") + k;
    throw InputError(spec.where.empty() ? spec.name : spec.where,
                     "unknown element kind '" + key + "'; valid: " + valid);
  }
  return it->second.make(spec);
}

const ElementRegistry& elements() {
  static const ElementRegistry registry = [] {
    ElementRegistry r;
    r.add("lumped_fd", "concentrated-mass link, finite-difference bending, load form (banded, production)",
          [](const LinkSpec& s) { return std::make_unique<LumpedFdLink>(s); });
    r.add("lumped_fd_moment", "concentrated-mass link in the seed's moment form (dense, reference)",
          [](const LinkSpec& s) { return std::make_unique<LumpedFdMomentLink>(s); });
    r.add("rigid", "rigid link: no elastic DOFs, its mass only in the rigid reactions",
          [](const LinkSpec& s) { return std::make_unique<RigidLink>(s); });
    return r;
  }();
  return registry;
}

std::string element_kind(const LinkSpec& spec, const std::string& form) {
  if (spec.rigid) return "rigid";
  return form == "moment" ? "lumped_fd_moment" : "lumped_fd";
}

std::unique_ptr<LinkElement> make_link_element(const LinkSpec& spec, const std::string& form) {
  return elements().make(element_kind(spec, form), spec);
}

}  // namespace flexlink

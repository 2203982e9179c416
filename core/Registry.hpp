#pragma once
// Registry<Base>: the one place where a YAML `type:` string becomes an object. The key is the YAML
// value, the help text is what the CLI shows; an unknown key is an InputError listing the valid
// ones. Registries are built once, from an explicit list (no static self-registration), and are
// immutable afterwards.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/Error.hpp"
#include "core/SceneReader.hpp"

namespace flexlink {

// Refuses the `type` node's value, listing the valid keys and the closest one: the words of every
// registry's unknown type (this one's and integrators/IntegratorParse's).
[[noreturn]] inline void fail_unknown_type(const SceneNode& type, const std::vector<std::string>& keys) {
  const std::string key = type.text();
  std::string valid;
  for (const auto& k : keys) valid += (valid.empty() ? "" : ", ") + k;
  std::string msg = "unknown type '" + key + "'";
  const std::string near = closest_match(key, keys);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  type.fail(msg + "; valid: " + valid);
}

template <class Base, class... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Base>(const SceneNode&, Args...)>;
  struct Entry {
    std::string help;
    Factory make;
  };

  void add(const std::string& key, std::string help, Factory make) {
    entries_.emplace(key, Entry{std::move(help), std::move(make)});
  }

  std::vector<std::string> keys() const {
    std::vector<std::string> out;
    for (const auto& [k, e] : entries_) out.push_back(k);
    return out;
  }
  const std::string& help(const std::string& key) const { return entries_.at(key).help; }

  // Builds the object named by node's `type` key.
  std::unique_ptr<Base> make(const SceneNode& node, Args... args) const {
    const SceneNode type = node.at("type");
    const std::string key = type.text();
    const auto it = entries_.find(key);
    if (it == entries_.end()) fail_unknown_type(type, keys());
    return it->second.make(node, args...);
  }

 private:
  std::map<std::string, Entry> entries_;
};

}  // namespace flexlink

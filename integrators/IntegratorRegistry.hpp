#pragma once
// integrator.type -> Integrator, in two typed steps: parse (the scene's `integrator:` map ->
// IntegratorParams, done in the scene layer, integrators/IntegratorParse.cpp) and make
// (IntegratorParams -> Integrator, plain values only). One entry per scheme; built once, from an
// explicit list (no static self-registration), immutable afterwards. Nothing here reads YAML: a
// caller that wants a scheme of its own (an analysis, a benchmark, a test) builds it from typed
// values, e.g. integrators().make(NewmarkParams{}).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "integrators/Integrator.hpp"
#include "integrators/IntegratorParams.hpp"

namespace flexlink {

class SceneNode;  // core/SceneReader.hpp, seen only by the parse functions

struct IntegratorEntry {
  std::string name;  // the `type:` key
  std::string help;  // what the CLI shows
  IntegratorParams defaults;
  // The `integrator:` map (its type already matched) -> params; errors at the keys' file:line:col.
  std::function<IntegratorParams(const SceneNode&)> parse;
  // Params of this entry's type -> the scheme; refused values (problem()) throw Error.
  std::function<std::unique_ptr<Integrator>(const IntegratorParams&)> make;
  std::function<std::string(const IntegratorParams&)> describe;  // = make(params)->name()
};

class IntegratorRegistry {
 public:
  void add(IntegratorEntry entry);
  std::vector<std::string> keys() const;  // sorted
  // The entry of `type`; Error when there is none.
  const IntegratorEntry& at(const std::string& type) const;
  const std::string& help(const std::string& type) const { return at(type).help; }
  const IntegratorParams& defaults(const std::string& type) const { return at(type).defaults; }

  // The scene layer's step: the `integrator:` map -> params (an unknown type names the valid ones
  // and the closest, at type's file:line:col). Defined in integrators/IntegratorParse.cpp.
  IntegratorParams parse(const SceneNode& node) const;
  std::unique_ptr<Integrator> make(const IntegratorParams& params) const;
  std::string describe(const IntegratorParams& params) const;

 private:
  std::map<std::string, IntegratorEntry> entries_;
};

const IntegratorRegistry& integrators();

// The scheme of a run whose scene names none: Newmark's average acceleration (NewmarkParams{}).
// (A scene of hermite_fe links defaults to generalized-alpha instead: analyses/Accuracy's
// default_integrator.)
inline IntegratorParams default_integrator_params() { return NewmarkParams{}; }

}  // namespace flexlink

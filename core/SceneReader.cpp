#include "core/SceneReader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace flexlink {

namespace {

template <class List>
std::string join(const List& items) {
  std::string out;
  for (const auto& s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string mark_text(const std::string& file, const YAML::Mark& mark) {
  const std::string name = printable(file, 4096);
  if (mark.is_null()) return name;
  return name + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string show(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + printable(node.Scalar()) + "'";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "nothing";
}

// Deepest key path a scene has (mechanism.links.<link>.section.circle.diameter is 6): a longer
// --set path names no key, and is refused before it is walked.
constexpr std::size_t kMaxKeyDepth = 16;

// Maps whose selector key picks the set of other keys they accept: a --set that changes the
// selector starts the map afresh (the keys of the old choice would be unknown to the new one).
bool is_selector(const std::vector<std::string>& keys) {
  const std::size_t n = keys.size();
  return (n == 2 && keys[0] == "integrator" && keys[1] == "type") ||
         (n == 3 && keys[0] == "mechanism" && keys[1] == "drive" && keys[2] == "law");
}

// Walks (and where needed creates) the maps along keys[0..n-2] and sets the last key. Iterative:
// the depth is capped above, but no path length may grow the stack.
void set_path(YAML::Node root, const std::vector<std::string>& keys, const YAML::Node& value) {
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node child = node[keys[i]];
    if (!child || !child.IsMap()) {
      node[keys[i]] = YAML::Node(YAML::NodeType::Map);
      child.reset(node[keys[i]]);
    }
    node.reset(child);
  }
  node[keys.back()] = value;
}

// The map that holds keys.back().
YAML::Node parent_map(YAML::Node root, const std::vector<std::string>& keys) {
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node child = node[keys[i]];
    if (!child || !child.IsMap()) return YAML::Node();
    node.reset(child);
  }
  return node;
}

}  // namespace

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    // Levenshtein distance, two rows.
    std::vector<std::size_t> prev(c.size() + 1), cur(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        const std::size_t sub = prev[j - 1] + (word[i - 1] == c[j - 1] ? 0 : 1);
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
      }
      std::swap(prev, cur);
    }
    if (prev[c.size()] < best_distance) {
      best_distance = prev[c.size()];
      best = c;
    }
  }
  return best;
}

SceneNode::SceneNode(YAML::Node node, std::shared_ptr<const SceneSource> source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

std::string SceneNode::where() const {
  for (const auto& p : source_->overridden) {
    if (path_ == p || path_.rfind(p + ".", 0) == 0 || path_.rfind(p + "[", 0) == 0) return "--set " + printable(p);
  }
  // A map (or key) that an override created on its way has no place in the file: name the override.
  if (node_.Mark().is_null())
    for (const auto& p : source_->overridden)
      if (!path_.empty() && p.rfind(path_ + ".", 0) == 0) return "--set " + printable(p);
  return mark_text(source_->file, node_.Mark());
}

void SceneNode::fail(const std::string& message) const {
  const std::string what = path_.empty() ? message : "'" + printable(path_) + "': " + message;
  throw InputError(where(), what);
}

void SceneNode::require_map() const {
  if (!node_.IsMap()) fail("expected a map of keys, found " + show(node_));
}

void SceneNode::allow(std::initializer_list<const char*> keys) const {
  allow(std::vector<std::string>(keys.begin(), keys.end()));
}

void SceneNode::allow(const std::vector<std::string>& known) const {
  require_map();
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("<") + show(it->first) + ">";
    const std::string where_key =
        SceneNode(it->first, source_, child_path(path_, key)).where();
    if (!seen.insert(key).second)
      throw InputError(where_key, "duplicate key '" + printable(child_path(path_, key)) + "'");
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string msg = "unknown key '" + printable(child_path(path_, key)) + "'";
      const std::string near = closest_match(key, known);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      msg += "; valid keys here: " + join(known);
      throw InputError(where_key, msg);
    }
  }
}

bool SceneNode::has(const std::string& key) const {
  require_map();
  return static_cast<bool>(node_[key]);
}

SceneNode SceneNode::at(const std::string& key) const {
  require_map();
  const YAML::Node child = node_[key];
  if (!child) fail("missing required key '" + child_path(path_, key) + "'");
  if (child.IsNull()) {
    SceneNode(child, source_, child_path(path_, key)).fail("has no value");
  }
  return SceneNode(child, source_, child_path(path_, key));
}

std::optional<SceneNode> SceneNode::find(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return at(key);
}

std::vector<std::string> SceneNode::keys() const {
  require_map();
  std::vector<std::string> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.Scalar());
  return out;
}

std::vector<SceneNode> SceneNode::items() const {
  if (!node_.IsSequence()) fail("expected a list, found " + show(node_));
  std::vector<SceneNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(node_[i], source_, path_ + "[" + std::to_string(i) + "]");
  return out;
}

double SceneNode::number() const {
  if (!node_.IsScalar()) fail("expected a number, found " + show(node_));
  double value = 0;
  if (!YAML::convert<double>::decode(node_, value)) fail("expected a number, found " + show(node_));
  if (!std::isfinite(value)) fail("expected a finite number, found " + show(node_));
  return value;
}

double SceneNode::positive() const {
  const double v = number();
  if (!(v > 0)) fail("must be positive, found " + show(node_));
  return v;
}

double SceneNode::non_negative() const {
  const double v = number();
  if (v < 0) fail("must not be negative, found " + show(node_));
  return v;
}

long SceneNode::integer(long min, long max) const {
  const double v = number();
  if (v != std::floor(v)) fail("expected a whole number, found " + show(node_));
  if (v < static_cast<double>(min) || v > static_cast<double>(max))
    fail("must be between " + std::to_string(min) + " and " + std::to_string(max) + ", found " +
         show(node_));
  return static_cast<long>(v);
}

bool SceneNode::boolean() const {
  bool value = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value))
    fail("expected true or false, found " + show(node_));
  return value;
}

std::string SceneNode::text() const {
  if (!node_.IsScalar()) fail("expected a word, found " + show(node_));
  return node_.Scalar();
}

std::string SceneNode::choice(std::initializer_list<const char*> options) const {
  const std::string value = text();
  for (const char* o : options)
    if (value == o) return value;
  std::string msg = "unknown value '" + printable(value) + "'";
  const std::string near = closest_match(value, std::vector<std::string>(options.begin(), options.end()));
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  fail(msg + "; valid: " + join(options));
}

double SceneNode::number(const std::string& key, double fallback) const {
  return has(key) ? at(key).number() : fallback;
}
double SceneNode::positive(const std::string& key, double fallback) const {
  return has(key) ? at(key).positive() : fallback;
}
double SceneNode::non_negative(const std::string& key, double fallback) const {
  return has(key) ? at(key).non_negative() : fallback;
}
long SceneNode::integer(const std::string& key, long fallback, long min, long max) const {
  return has(key) ? at(key).integer(min, max) : fallback;
}
bool SceneNode::boolean(const std::string& key, bool fallback) const {
  return has(key) ? at(key).boolean() : fallback;
}
std::string SceneNode::choice(const std::string& key, const char* fallback,
                              std::initializer_list<const char*> options) const {
  return has(key) ? at(key).choice(options) : std::string(fallback);
}

YAML::Node parse_scene(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(mark_text(file, e.mark), "malformed YAML: " + e.msg);
  }
}

SceneNode load_scene_tree(const std::string& file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw InputError(printable(file, 4096), "is a directory, not a scene file");
  std::ifstream in(file);
  if (!in) throw InputError(printable(file, 4096), "cannot open the scene file");
  std::stringstream text;
  text << in.rdbuf();
  return scene_tree(parse_scene(text.str(), file), file, overrides);
}

SceneNode scene_tree(YAML::Node root, const std::string& file, const std::vector<std::string>& overrides) {
  auto source = std::make_shared<SceneSource>();
  source->file = file;
  if (!root.IsMap()) throw InputError(printable(file, 4096), "a scene must be a map of keys");
  struct Applied {
    std::vector<std::string> keys;
    YAML::Node value;
    std::string path;
  };
  std::vector<Applied> applied;
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set " + printable(o), "expected key.path=value");
    const std::string path = o.substr(0, eq);
    const std::string shown = "--set " + printable(path);
    std::vector<std::string> keys;
    for (std::size_t start = 0;;) {
      const std::size_t dot = path.find('.', start);
      const std::string k = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (k.empty()) throw InputError(shown, "empty key in '" + printable(path) + "'");
      keys.push_back(k);
      if (keys.size() > kMaxKeyDepth)
        throw InputError(shown, fmt::format("the key path has more than {} components; no scene key is that deep",
                                            kMaxKeyDepth));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw InputError(shown, "malformed value: " + e.msg);
    }
    if (value.IsNull()) throw InputError(shown, "has no value");
    if (is_selector(keys)) {
      // A new scheme (or drive law) replaces the map: the file's keys for the old choice go, the
      // keys given with earlier --set for this map are applied again on top (and checked by the
      // new choice's reader, which names that --set if it does not know them).
      YAML::Node map = parent_map(root, keys);
      const YAML::Node old = map ? map[keys.back()] : YAML::Node();
      const bool same = old && old.IsScalar() && value.IsScalar() && old.Scalar() == value.Scalar();
      if (map && !same) {
        std::vector<std::string> prefix(keys.begin(), keys.end() - 1);
        set_path(root, prefix, YAML::Node(YAML::NodeType::Map));
        for (const Applied& a : applied)
          if (a.keys.size() > prefix.size() && std::equal(prefix.begin(), prefix.end(), a.keys.begin()))
            set_path(root, a.keys, a.value);
      }
    }
    set_path(root, keys, value);
    source->overridden.insert(path);
    applied.push_back({std::move(keys), value, path});
  }
  return SceneNode(root, source, "");
}

}  // namespace flexlink

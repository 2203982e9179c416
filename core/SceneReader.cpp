#include "core/SceneReader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/Error.hpp"

namespace flexlink {

namespace {

std::string join(std::initializer_list<const char*> items) {
  std::string out;
  for (const char* s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string mark_text(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null()) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string show(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "nothing";
}

void set_path(YAML::Node node, const std::vector<std::string>& keys, std::size_t i,
              const YAML::Node& value) {
  if (i + 1 == keys.size()) {
    node[keys[i]] = value;
    return;
  }
  if (!node[keys[i]] || !node[keys[i]].IsMap()) node[keys[i]] = YAML::Node(YAML::NodeType::Map);
  set_path(node[keys[i]], keys, i + 1, value);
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
    if (path_ == p || path_.rfind(p + ".", 0) == 0 || path_.rfind(p + "[", 0) == 0) return "--set " + p;
  }
  return mark_text(source_->file, node_.Mark());
}

void SceneNode::fail(const std::string& message) const {
  const std::string what = path_.empty() ? message : "'" + path_ + "': " + message;
  throw InputError(where(), what);
}

void SceneNode::require_map() const {
  if (!node_.IsMap()) fail("expected a map of keys, found " + show(node_));
}

void SceneNode::allow(std::initializer_list<const char*> keys) const {
  require_map();
  std::vector<std::string> known(keys.begin(), keys.end());
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string where_key =
        SceneNode(it->first, source_, child_path(path_, key)).where();
    if (!seen.insert(key).second)
      throw InputError(where_key, "duplicate key '" + child_path(path_, key) + "'");
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string msg = "unknown key '" + child_path(path_, key) + "'";
      const std::string near = closest_match(key, known);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      msg += "; valid keys here: " + join(keys);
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
  std::string msg = "unknown value '" + value + "'";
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
  std::ifstream in(file);
  if (!in) throw InputError(file, "cannot open the scene file");
  std::stringstream text;
  text << in.rdbuf();
  return scene_tree(parse_scene(text.str(), file), file, overrides);
}

SceneNode scene_tree(YAML::Node root, const std::string& file, const std::vector<std::string>& overrides) {
  auto source = std::make_shared<SceneSource>();
  source->file = file;
  if (!root.IsMap()) throw InputError(file, "a scene must be a map of keys");
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set " + o, "expected key.path=value");
    const std::string path = o.substr(0, eq);
    std::vector<std::string> keys;
    std::stringstream ss(path);
    for (std::string k; std::getline(ss, k, '.');) {
      if (k.empty()) throw InputError("--set " + o, "empty key in '" + path + "'");
      keys.push_back(k);
    }
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw InputError("--set " + path, "malformed value: " + e.msg);
    }
    if (value.IsNull()) throw InputError("--set " + path, "has no value");
    set_path(root, keys, 0, value);
    source->overridden.insert(path);
  }
  return SceneNode(root, source, "");
}

}  // namespace flexlink

#pragma once
// Checked access to a YAML scene. A SceneNode is a view of one YAML node together with where it
// came from, so that every complaint names file:line:column (or the --set override that put the
// value there). Maps are checked against the keys their reader knows: an unknown key is an error
// that names the closest known key.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace flexlink {

struct SceneSource {
  std::string file;                  // path as given by the user
  std::set<std::string> overridden;  // dotted paths set with --set
};

class SceneNode {
 public:
  SceneNode(YAML::Node node, std::shared_ptr<const SceneSource> source, std::string path);

  const std::string& path() const { return path_; }
  std::string where() const;  // "file:line:col" or "--set a.b"
  [[noreturn]] void fail(const std::string& message) const;

  // Maps
  void allow(std::initializer_list<const char*> keys) const;  // unknown/duplicate keys -> error
  void allow(const std::vector<std::string>& keys) const;
  bool has(const std::string& key) const;
  SceneNode at(const std::string& key) const;                 // required
  std::optional<SceneNode> find(const std::string& key) const;
  std::vector<std::string> keys() const;                      // in file order
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  std::vector<SceneNode> items() const;                       // sequence elements

  // Scalars
  double number() const;                 // finite real
  double positive() const;               // > 0
  double non_negative() const;           // >= 0
  long integer(long min, long max) const;
  bool boolean() const;
  std::string text() const;
  std::string choice(std::initializer_list<const char*> options) const;

  // Shorthands for optional keys of a map.
  double number(const std::string& key, double fallback) const;
  double positive(const std::string& key, double fallback) const;
  double non_negative(const std::string& key, double fallback) const;
  long integer(const std::string& key, long fallback, long min, long max) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string choice(const std::string& key, const char* fallback,
                     std::initializer_list<const char*> options) const;

 private:
  void require_map() const;
  YAML::Node node_;
  std::shared_ptr<const SceneSource> source_;
  std::string path_;
};

// Parses the file, applies "key.path=value" overrides (value parsed as YAML, so typed like the
// file), and returns the root. Parse errors become InputError with file:line:column.
SceneNode load_scene_tree(const std::string& file, const std::vector<std::string>& overrides);
// The two halves of load_scene_tree, for scenes that do not come from a file on disk (the Python
// module keeps a scene's text, or builds the tree from a dict): parse_scene() parses `text` as the
// contents of `file` (errors name file:line:col); scene_tree() checks that `root` is a map, applies
// the overrides to it (it is modified: pass a fresh tree) and returns it with `file` as its source.
YAML::Node parse_scene(const std::string& text, const std::string& file);
SceneNode scene_tree(YAML::Node root, const std::string& file, const std::vector<std::string>& overrides);

// Closest candidate by edit distance, or "" when nothing is reasonably close.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace flexlink

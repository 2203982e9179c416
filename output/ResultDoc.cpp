#include "output/ResultDoc.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>

#include "output/JsonText.hpp"
#include "output/OutputDirectory.hpp"
#include "output/Recorder.hpp"

namespace flexlink {

ResultDoc::ResultDoc(const std::vector<double>& xs) : kind_(Kind::array) {
  for (double x : xs) elements_.emplace_back(x);
}
ResultDoc::ResultDoc(const std::vector<std::string>& xs) : kind_(Kind::array) {
  for (const std::string& x : xs) elements_.emplace_back(x);
}
ResultDoc ResultDoc::object() {
  ResultDoc d;
  d.kind_ = Kind::object;
  return d;
}
ResultDoc ResultDoc::array() {
  ResultDoc d;
  d.kind_ = Kind::array;
  return d;
}

ResultDoc& ResultDoc::operator[](const std::string& key) {
  if (kind_ == Kind::null) kind_ = Kind::object;
  for (auto& [k, v] : members_)
    if (k == key) return v;
  members_.emplace_back(key, ResultDoc());
  return members_.back().second;
}

const ResultDoc* ResultDoc::find(const std::string& key) const {
  for (const auto& [k, v] : members_)
    if (k == key) return &v;
  return nullptr;
}

ResultDoc& ResultDoc::push(ResultDoc value) {
  if (kind_ == Kind::null) kind_ = Kind::array;
  elements_.push_back(std::move(value));
  return elements_.back();
}

std::string csv_number(double x) { return std::isfinite(x) ? fmt::format("{}", x == 0 ? 0.0 : x) : ""; }

void ResultDoc::write(std::string& out, int depth) const {
  auto o = std::back_inserter(out);
  switch (kind_) {
    case Kind::null: out += "null"; return;
    case Kind::boolean: out += integer_ ? "true" : "false"; return;
    case Kind::integer: fmt::format_to(o, "{}", integer_); return;
    case Kind::number:
      out += std::isfinite(number_) ? fmt::format("{}", number_ == 0 ? 0.0 : number_) : "null";
      return;
    case Kind::string: out += '"' + json_escape(text_) + '"'; return;
    case Kind::array:
    case Kind::object: break;
  }
  const bool object = kind_ == Kind::object;
  const std::size_t n = object ? members_.size() : elements_.size();
  const bool lines = depth < 2 && n > 0;
  const std::string indent(2 * (depth + 1), ' ');
  out += object ? '{' : '[';
  for (std::size_t i = 0; i < n; ++i) {
    if (i) out += lines ? "," : ", ";
    if (lines) out += '\n' + indent;
    if (object) {
      out += '"' + json_escape(members_[i].first) + "\": ";
      members_[i].second.write(out, depth + 1);
    } else {
      elements_[i].write(out, depth + 1);
    }
  }
  if (lines) out += '\n' + std::string(2 * depth, ' ');
  out += object ? '}' : ']';
}

std::string ResultDoc::json() const {
  std::string out;
  write(out, 0);
  return out + '\n';
}

const std::filesystem::path& OutputSet::staging() const { return dir_.staging(); }

std::vector<std::string> OutputSet::publish(ResultDoc doc) {
  // "files": every other file of the set with its bytes (and rows): a directory with this
  // summary.json holds exactly these.
  ResultDoc& list = doc["files"] = ResultDoc::array();
  for (const FileEntry& f : files_) {
    ResultDoc& e = list.push(ResultDoc::object());
    e["name"] = f.name;
    e["bytes"] = static_cast<long>(f.bytes);
    if (f.rows >= 0) e["rows"] = f.rows;
  }
  {
    AtomicFile js(dir_.staging(), "summary.json");
    const std::string text = doc.json();
    js.buffer().append(text.data(), text.data() + text.size());
    js.commit();
  }
  std::vector<std::string> names;
  for (const FileEntry& f : files_) names.push_back(f.name);
  dir_.publish(names, "summary.json");
  std::vector<std::string> paths;
  for (const std::string& n : names) paths.push_back((dir_.path() / n).string());
  paths.push_back((dir_.path() / "summary.json").string());
  return paths;
}

}  // namespace flexlink

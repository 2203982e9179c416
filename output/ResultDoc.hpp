#pragma once
// The result document of an analysis: one tree of values (null, booleans, integers, numbers,
// strings, arrays, objects with their members in the order given) that is written as summary.json
// (json()) and handed to Python as a dict (python/flexlink_py.cpp: to_python) — the same keys and
// the same doubles in both. A number that is not finite is null in both (never NaN or Inf in an
// output): a peak that does not exist (a resonant speed) or a missing frequency.
//
// The output set (OutputSet below) lists every file it staged with its bytes and rows, and publishes
// them with summary.json last (output/OutputDirectory).
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace flexlink {

class OutputDirectory;

class ResultDoc {
 public:
  enum class Kind { null, boolean, integer, number, string, array, object };

  ResultDoc() = default;  // null
  ResultDoc(std::nullptr_t) {}
  ResultDoc(bool b) : kind_(Kind::boolean), integer_(b) {}
  ResultDoc(int i) : kind_(Kind::integer), integer_(i) {}
  ResultDoc(long i) : kind_(Kind::integer), integer_(i) {}
  ResultDoc(long long i) : kind_(Kind::integer), integer_(static_cast<long>(i)) {}
  ResultDoc(unsigned long i) : kind_(Kind::integer), integer_(static_cast<long>(i)) {}
  ResultDoc(double x) : kind_(Kind::number), number_(x) {}
  ResultDoc(std::string s) : kind_(Kind::string), text_(std::move(s)) {}
  ResultDoc(const char* s) : kind_(Kind::string), text_(s) {}
  ResultDoc(const std::vector<double>& xs);       // an array of numbers
  ResultDoc(const std::vector<std::string>& xs);  // an array of strings
  static ResultDoc object();
  static ResultDoc array();

  Kind kind() const { return kind_; }
  bool boolean() const { return integer_ != 0; }
  long integer() const { return integer_; }
  double number() const { return number_; }
  const std::string& text() const { return text_; }
  // An object's members in order, an array's elements.
  const std::vector<std::pair<std::string, ResultDoc>>& members() const { return members_; }
  const std::vector<ResultDoc>& elements() const { return elements_; }

  // The member `key` of an object (appended, null, when new); a null value becomes an object.
  ResultDoc& operator[](const std::string& key);
  const ResultDoc* find(const std::string& key) const;
  // Appends to an array (a null value becomes an array); returns the new element.
  ResultDoc& push(ResultDoc value);

  // JSON text: the shortest text that reads back as the same double, -0 as 0, null for a number
  // that is not finite; objects and arrays one member per line to depth 2, inline below.
  std::string json() const;

 private:
  void write(std::string& out, int depth) const;
  Kind kind_ = Kind::null;
  long integer_ = 0;
  double number_ = 0;
  std::string text_;
  std::vector<std::pair<std::string, ResultDoc>> members_;
  std::vector<ResultDoc> elements_;
};

// A number as every output writes it: the shortest text that reads back exactly, -0 as 0; the
// empty string (an empty CSV field) for a value that is not finite.
std::string csv_number(double x);

// One file of an output set, as summary.json lists it.
struct FileEntry {
  std::string name;
  std::size_t bytes = 0;
  long rows = -1;  // data rows of a CSV file (lines after the header); -1: not a table
};

// The files an analysis staged in an OutputDirectory: add() them as they are committed, then
// publish(doc) writes doc with "files" appended as summary.json and publishes the set with it last.
class OutputSet {
 public:
  explicit OutputSet(OutputDirectory& dir) : dir_(dir) {}
  const std::filesystem::path& staging() const;
  void add(FileEntry f) { files_.push_back(std::move(f)); }
  const std::vector<FileEntry>& files() const { return files_; }
  // The paths as published in the output directory, summary.json last.
  std::vector<std::string> publish(ResultDoc doc);

 private:
  OutputDirectory& dir_;
  std::vector<FileEntry> files_;
};

}  // namespace flexlink

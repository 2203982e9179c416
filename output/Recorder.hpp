#pragma once
// Output: CSV files streamed to disk under a temporary name and renamed into place only when the
// run completes, so a directory never holds a half-written file that looks complete.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/Scene.hpp"
#include "core/SecondOrderSystem.hpp"
#include "model/ElasticModel.hpp"
#include "output/Extremes.hpp"

namespace flexlink {

// A file written as "<dir>/.<name>.<pid>.partial" and renamed to "<dir>/<name>" by commit() once
// it is flushed and synced. Destroyed without commit(), it removes the partial file. Every failure
// (open, write, flush, close, rename) is an Error naming the file and the reason ("No space left on
// device"). A run writes its AtomicFiles into OutputDirectory's staging directory.
class AtomicFile {
 public:
  AtomicFile(const std::filesystem::path& dir, const std::string& name);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  fmt::memory_buffer& buffer() { return buffer_; }
  void flush_if_large();  // writes the buffer out once it holds more than ~1 MiB
  void commit();
  const std::filesystem::path& path() const { return final_; }
  // Bytes and lines ('\n') written so far (after commit(): the whole file).
  std::size_t bytes() const { return bytes_; }
  std::size_t lines() const { return lines_; }

 private:
  void write_out();
  [[noreturn]] void fail(const char* what, int err);
  std::filesystem::path final_, partial_;
  std::FILE* file_ = nullptr;
  fmt::memory_buffer buffer_;
  std::size_t bytes_ = 0, lines_ = 0;
};

// The numbers of one recorded step, column by column as the CSV files hold them, and the per-link
// extremes. Columns are output stations of the elements ("coupler.7" = the coupler's 7th station);
// values come from LinkElement::output(). The Recorder writes these rows; in-memory results (the
// Python module) copy them, so both hold the same doubles.
class RecordRows {
 public:
  // Selects the columns (output.links / output.points) and checks them against the model;
  // InputError naming the scene key when they do not fit.
  RecordRows(const Scene& scene, const ElasticModel& model);
  // Computes the rows of the step at rigid.t from the model's global DOF values u (the model's
  // elements are at rigid.t). The extremes are observe()'s.
  void compute(const RigidState& rigid, const Vector& u);
  // Updates the extremes with the step at t from u (the model's elements at t): call it at every
  // computed step, recorded or not. Computes only the fields the summary reports (deflection, and
  // moment and stress when asked for) of every link, into buffers kept between calls.
  void observe(double t, const Vector& u);

  const OutputSpec& spec() const { return spec_; }
  // Column names after "t", in file order: deflection.csv and moment.csv share field_columns().
  std::vector<std::string> field_columns() const;
  std::vector<std::string> stress_columns() const;
  std::vector<std::string> reaction_columns() const;  // "T", then "<hinge>.x", "<hinge>.y"
  // loads.csv (with reactions, when the mechanism has process loads or springs): "T", its parts
  // "T_inertia", "T_loads", "T_springs", every load's "<load>.x", "<load>.y" (N, global) or
  // "<load>.torque" (N m), every spring's "<spring>.length" (m) and "<spring>.tension" (N), and
  // "V_springs" (J). Empty without loads.
  std::vector<std::string> load_columns() const;
  const std::vector<double>& loads() const { return loads_; }
  // The per-station fields beyond deflection, moment and stress (output.fields slope, axial,
  // axial_stress, combined: two files), each over the selected links that provide it.
  enum Extra { kSlopeRow, kAxialRow, kAxialStressRow, kStressMaxRow, kStressMinRow, kExtraRows };
  static const char* extra_file(int which);  // "slope.csv", ...
  bool extra_asked(int which) const;
  std::vector<std::string> extra_columns(int which) const;
  const std::vector<double>& extra(int which) const { return extra_[which].row; }
  // Elastic hinge displacements (output.fields hinges): "<hinge>.x", "<hinge>.y" (m, global frame)
  // of every joint whose translation is a DOF of a link element (hermite_fe's shared and sliding
  // hinges; held hinges have none).
  std::vector<std::string> hinge_columns() const;
  const std::vector<double>& hinges() const { return hinges_; }
  // The rows of the last compute() (empty for a field not asked for).
  double t() const { return t_; }
  const std::vector<double>& deflection() const { return deflection_; }
  const std::vector<double>& moment() const { return moment_; }
  const std::vector<double>& stress() const { return stress_; }
  const std::vector<double>& reactions() const { return reactions_; }
  const std::vector<LinkExtremes>& extremes() const { return extremes_.links(); }

 private:
  struct Column {
    int link, station;
  };
  void select_columns(const OutputSpec& spec);
  void select_extra_columns(const Scene& scene);  // after select_columns() and fields_
  std::vector<std::string> names(const std::vector<Column>& columns) const;

  const ElasticModel& model_;
  OutputSpec spec_;
  std::vector<Column> columns_;         // field columns, in file order
  std::vector<Column> stress_columns_;  // the columns of links that give stress
  std::vector<unsigned> fields_;        // per link: the fields computed at recorded steps
  Extremes extremes_;
  std::vector<StationOutput> values_;  // per link, at the current recorded step
  Eigen::VectorXd local_;
  double t_ = 0;
  std::vector<double> deflection_, moment_, stress_, reactions_, loads_;
  struct ExtraRow {
    unsigned field = 0;            // the element field behind it
    std::vector<Column> columns;   // the selected links' stations that provide it
    std::vector<double> row;       // empty when not asked for
  };
  ExtraRow extra_[kExtraRows];
  struct HingeColumn {
    std::string name;
    int link, end;  // the link element whose end carries the hinge's translation DOFs
  };
  std::vector<HingeColumn> hinge_columns_;
  std::vector<double> hinges_;
  Eigen::Vector2d hinge_;
};

// Writes the fields the scene asks for at each recorded step (the rows of RecordRows).
class Recorder {
 public:
  Recorder(const Scene& scene, const ElasticModel& model, const std::filesystem::path& dir);
  // u: the model's global DOF values at rigid.t (the model's elements are at rigid.t).
  void record(const RigidState& rigid, const Vector& u);
  // RecordRows::observe: at every computed step.
  void observe(double t, const Vector& u) { rows_.observe(t, u); }
  void commit();
  const std::vector<LinkExtremes>& extremes() const { return rows_.extremes(); }
  std::vector<std::string> files() const;

 private:
  std::filesystem::path dir_;  // created before the rows check the columns
  RecordRows rows_;
  std::vector<std::unique_ptr<AtomicFile>> files_;
  AtomicFile *deflection_ = nullptr, *moment_ = nullptr, *stress_ = nullptr, *reactions_ = nullptr;
  AtomicFile* loads_ = nullptr;
  AtomicFile* extra_[RecordRows::kExtraRows] = {};
  AtomicFile* hinges_ = nullptr;
};

}  // namespace flexlink

#pragma once
// The output directory of one run, kept consistent whatever happens to the run:
//  - it is locked for the run (flock on the directory itself, no lock file): a second run into the
//    same directory is refused at once with an Error naming it, instead of both writing the same
//    files;
//  - every file of the run is written into a fresh hidden staging directory inside it
//    ("<dir>/.flexlink-run-XXXXXX", unique per run), so no file of the directory is touched until
//    the whole run has succeeded;
//  - publish() then removes the previous run's files (summary.json first, so the directory never
//    holds a summary.json beside files that are not its own), moves the new ones in, and moves
//    summary.json in last: a directory with a summary.json holds exactly the files it lists;
//  - destroyed without publish() (an error, an interrupt), it removes the staging directory and
//    leaves the previous run's set as it was. A run killed outright leaves only its hidden staging
//    directory, which the next run into that directory removes.
#include <filesystem>
#include <string>
#include <vector>

namespace flexlink {

class OutputDirectory {
 public:
  // The file names a flexlink run writes into its output directory; publish() removes those of a
  // previous run (and whatever else the previous summary.json listed) that the new run does not
  // write again.
  static const std::vector<std::string>& known_names();

  // Creates `dir` if needed, locks it, removes stale staging directories and makes a fresh one.
  // Throws Error (exit 3) when it cannot, or when another run holds the lock.
  explicit OutputDirectory(const std::filesystem::path& dir);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  const std::filesystem::path& path() const { return dir_; }
  const std::filesystem::path& staging() const { return staging_; }

  // Moves staging()/name for every name of `files` into path(), then staging()/last (the
  // summary). Throws Error naming the file and the reason when a move fails; the files already
  // moved are removed again then, so a failed publish leaves no summary.json and no partial set.
  void publish(const std::vector<std::string>& files, const std::string& last);

 private:
  std::filesystem::path dir_, staging_;
  int lock_fd_ = -1;
  bool published_ = false;
};

}  // namespace flexlink

#include "output/OutputDirectory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <set>

#include <fmt/format.h>

#include "core/Error.hpp"

namespace flexlink {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStagingPrefix = ".flexlink-run-";

// A name publish() may remove: a plain file name of the directory itself, never a path or a
// hidden file.
bool plain_name(const std::string& name) {
  return !name.empty() && name[0] != '.' && name.find('/') == std::string::npos;
}

// The file names the previous run's summary.json lists under "files" (it is JSON, which yaml-cpp
// reads); none when it is absent or unreadable.
std::vector<std::string> listed_in_summary(const fs::path& summary) {
  std::vector<std::string> names;
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec)) return names;
  try {
    const YAML::Node root = YAML::LoadFile(summary.string());
    if (root.IsMap() && root["files"] && root["files"].IsSequence())
      for (const YAML::Node& f : root["files"])
        if (f.IsMap() && f["name"] && f["name"].IsScalar()) names.push_back(f["name"].Scalar());
  } catch (const YAML::Exception&) {
    // Not a summary flexlink wrote: only the known names are removed.
  }
  return names;
}

}  // namespace

const std::vector<std::string>& OutputDirectory::known_names() {
  static const std::vector<std::string> names{
      "deflection.csv", "moment.csv",     "stress.csv",     "slope.csv",   "axial.csv",
      "axial_stress.csv", "stress_max.csv", "stress_min.csv", "hinges.csv",  "reactions.csv",
      "report.html",    "summary.json",   "modes.csv",      "sweep.csv",   "fatigue.csv", "fatigue_sweep.csv",
      "loads.csv"};
  return names;
}

OutputDirectory::OutputDirectory(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_))
    throw Error(fmt::format("{}: cannot create the output directory: {}", dir_.string(),
                            ec ? ec.message() : "a file of that name exists"));
  lock_fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (lock_fd_ < 0)
    throw Error(fmt::format("{}: cannot open the output directory: {}", dir_.string(), std::strerror(errno)));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    if (err == EWOULDBLOCK)
      throw Error(fmt::format("{}: another flexlink run is writing into this output directory; wait for it to "
                              "finish or choose another --out",
                              dir_.string()));
    throw Error(fmt::format("{}: cannot lock the output directory: {}", dir_.string(), std::strerror(err)));
  }
  // Holding the lock, any staging directory here is one a killed run left behind.
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) == 0 && e.is_directory(ec)) fs::remove_all(e.path(), ec);
  }
  std::string pattern = (dir_ / (std::string(kStagingPrefix) + "XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) {
    const int err = errno;
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw Error(fmt::format("{}: cannot write into the output directory: {}", dir_.string(), std::strerror(err)));
  }
  staging_ = pattern;
}

OutputDirectory::~OutputDirectory() {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

void OutputDirectory::publish(const std::vector<std::string>& files, const std::string& last) {
  std::set<std::string> old(known_names().begin(), known_names().end());
  for (const std::string& name : listed_in_summary(dir_ / "summary.json"))
    if (plain_name(name)) old.insert(name);
  std::error_code ec;
  // The old summary goes first: from here until the new one arrives the directory claims nothing.
  for (const std::string& name : {std::string("summary.json"), last}) {
    fs::remove(dir_ / name, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw Error(fmt::format("{}: cannot remove the previous run's file: {}", (dir_ / name).string(), ec.message()));
  }
  for (const std::string& name : old) {
    if (std::find(files.begin(), files.end(), name) != files.end()) continue;  // replaced below
    const fs::path p = dir_ / name;
    if (fs::is_regular_file(fs::symlink_status(p, ec))) {
      fs::remove(p, ec);
      if (ec)
        throw Error(fmt::format("{}: cannot remove the previous run's file: {}", p.string(), ec.message()));
    }
  }
  std::vector<fs::path> moved;
  auto move_in = [&](const std::string& name) {
    const fs::path target = dir_ / name;
    fs::rename(staging_ / name, target, ec);
    if (ec) {
      std::error_code ignored;
      for (const fs::path& p : moved) fs::remove(p, ignored);
      throw Error(fmt::format("{}: cannot move the finished file into place: {}", target.string(), ec.message()));
    }
    moved.push_back(target);
  };
  for (const std::string& name : files) move_in(name);
  move_in(last);
  ::fsync(lock_fd_);  // the renames reach the disk with the directory
  published_ = true;
}

}  // namespace flexlink

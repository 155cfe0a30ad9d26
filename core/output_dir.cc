#include "core/output_dir.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/error.h"
#include "core/interrupt.h"

namespace crashlab::core {
namespace fs = std::filesystem;
namespace {

// Moves `from` to `to`, atomically: where `to` is a file already, the two
// are exchanged (the previous file is left at `from`, removed with the
// staging folder). A rename over an existing file would make ext4 write the
// new file's data out at once (its protection against a crash between the
// two, a millisecond a file); an exchange replaces it as atomically without
// that. Falls back to a plain rename where the file system cannot exchange.
void MoveIntoPlace(const fs::path& from, const fs::path& to, std::error_code& ec) {
  ec.clear();
  if (fs::is_regular_file(to, ec) && fs::is_regular_file(from, ec) &&
      ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) {
    return;
  }
  fs::rename(from, to, ec);
}

// `path` exists and is not a regular file or a directory, or is a directory
// where a file was meant: what it is, else empty.
std::string NotAPlainFile(const fs::path& path) {
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(path, ec);
  if (ec || !fs::exists(s)) return {};
  if (fs::is_symlink(s)) {
    const fs::file_status target = fs::status(path, ec);
    if (!ec && fs::is_regular_file(target)) return {};
    return "a symbolic link to something that is not a regular file";
  }
  if (fs::is_regular_file(s)) return {};
  if (fs::is_directory(s)) return "a directory";
  if (fs::is_character_file(s) || fs::is_block_file(s)) return "a device";
  if (fs::is_fifo(s)) return "a pipe";
  if (fs::is_socket(s)) return "a socket";
  return "not a regular file";
}

// Why this process cannot put a file named `target` into the folder `dir`
// (not writable for it, or `target` another user's in a shared folder with
// the sticky bit, such as /tmp, where only its owner may replace it), else
// empty. Checked for every file before any moves, so that a commit into a
// shared folder does not stop half-way.
std::string CannotReplace(const fs::path& dir, const fs::path& target) {
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    return std::string("the folder is not writable: ") + std::strerror(errno);
  }
  struct stat d {};
  struct stat t {};
  if (::stat(dir.c_str(), &d) != 0 || ::lstat(target.c_str(), &t) != 0) return {};
  const uid_t me = ::geteuid();
  if ((d.st_mode & S_ISVTX) != 0 && me != 0 && t.st_uid != me && d.st_uid != me) {
    return "another user's, in a shared (sticky) folder: only its owner may replace it";
  }
  return {};
}

// Writes `contents` to a new file at `path`. Not fsync'd: the outputs are
// staged and renamed into place whole, which is what keeps an interrupted or
// failed run from leaving half-written files; syncing each file for
// durability against a power cut cost 4 ms of a 25 ms `simulate`, as much as
// its physics.
void WriteNewFile(const fs::path& path, std::string_view contents, const std::string& name) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(name, 0, "", std::string("cannot write: ") + std::strerror(errno));
  std::size_t done = 0;
  int error = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = n < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    std::error_code ec;
    fs::remove(path, ec);
    throw InputError(name, 0, "", std::string("write failed: ") + std::strerror(error));
  }
}

// A fresh, empty folder `.<name>.<what>.<pid>` beside `target`, or, when
// the target's parent does not exist yet, in its nearest existing ancestor
// (the same file system; nothing is made until the outputs are complete).
fs::path MakeStagingFolder(const fs::path& target, const char* what) {
  const fs::path absolute = fs::absolute(target).lexically_normal();
  fs::path parent = absolute.parent_path();
  std::string name = absolute.filename().string();
  if (name.empty()) {  // "out/" normalises to "out/" with an empty filename
    name = parent.filename().string();
    parent = parent.parent_path();
  }
  std::error_code ec;
  while (!fs::exists(parent, ec) && parent.has_parent_path() && parent != parent.parent_path()) {
    parent = parent.parent_path();
  }
  if (!fs::is_directory(parent, ec)) {
    throw InputError(parent.string(), 0, "", "is not a folder; cannot write the output under it");
  }
  const fs::path staging =
      parent / ("." + name + "." + what + "." + std::to_string(static_cast<long>(::getpid())));
  fs::remove_all(staging, ec);
  RegisterTemporaryPath(staging.string());
  if (!fs::create_directory(staging, ec) || ec) {
    ReleaseTemporaryPath(staging.string());
    throw InputError(parent.string(), 0, "",
                     "cannot write the output here: " +
                         (ec ? ec.message() : std::string("staging folder exists")));
  }
  return staging;
}

// Makes the folders above `path` that are missing.
void MakeParents(const fs::path& path) {
  const fs::path parent = fs::absolute(path).lexically_normal().parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(parent.string(), 0, "", "cannot create folder: " + ec.message());
}

}  // namespace

void CheckOutputFolder(const fs::path& path, const std::string& flag) {
  if (path.empty()) throw InputError("", 0, flag, "empty; expected an output folder");
  const std::string what = NotAPlainFile(path);
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec)) {
    throw InputError("", 0, flag,
                     "'" + path.string() + "' is " + (what.empty() ? "a file" : what) +
                         "; expected an output folder (it is never replaced)");
  }
}

void CheckOutputFile(const fs::path& path, const std::string& flag) {
  if (path.empty()) throw InputError("", 0, flag, "empty; expected an output file");
  const std::string what = NotAPlainFile(path);
  if (!what.empty()) {
    throw InputError(
        "", 0, flag,
        "'" + path.string() + "' is " + what + "; expected a regular file (it is never replaced)");
  }
}

OutputDir::OutputDir(fs::path out, std::string flag) : out_(std::move(out)) {
  CheckOutputFolder(out_, flag);
  staging_ = MakeStagingFolder(out_, "staging");
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  ReleaseTemporaryPath(staging_.string());
}

fs::path OutputDir::Path(const std::string& name) const { return staging_ / name; }

fs::path OutputDir::Folder(const std::string& name) const {
  std::error_code ec;
  fs::create_directories(staging_ / name, ec);
  if (ec) throw InputError((out_ / name).string(), 0, "", "cannot create folder: " + ec.message());
  return staging_ / name;
}

void OutputDir::Write(const std::string& name, std::string_view contents) {
  const fs::path path = Path(name);
  if (path.has_parent_path()) Folder(fs::path(name).parent_path().string());
  WriteNewFile(path, contents, (out_ / name).string());
}

std::vector<std::string> OutputDir::Commit(const std::vector<std::string>& stale) {
  std::vector<std::string> removed;
  WithoutInterrupts([&] {
    std::error_code ec;
    if (!fs::exists(out_, ec)) {
      MakeParents(out_);
      // One rename: the whole set appears at once.
      fs::rename(staging_, out_, ec);
      if (ec) throw InputError(out_.string(), 0, "", "cannot move into place: " + ec.message());
      committed_ = true;
      ReleaseTemporaryPath(staging_.string());
      return;
    }
    if (!fs::is_directory(out_, ec)) {
      throw InputError(out_.string(), 0, "", "is no longer a folder; nothing written");
    }
    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(staging_, ec)) {
      files.push_back(e.path().filename());
    }
    // Check every target first, so that nothing moves unless everything can.
    for (const fs::path& f : files) {
      if (const std::string why = CannotReplace(out_, out_ / f); !why.empty()) {
        throw InputError((out_ / f).string(), 0, "", "cannot write: " + why + " (nothing written)");
      }
      const bool folder = fs::is_directory(staging_ / f, ec);
      const std::string what = NotAPlainFile(out_ / f);
      if (folder && (what.empty() || what == "a directory")) continue;  // a subfolder of outputs
      if (!what.empty()) {
        throw InputError((out_ / f).string(), 0, "",
                         "is " + what + "; an output never replaces one (nothing written)");
      }
    }
    // Files moved so far, and whether a previous one was exchanged out to the
    // staging folder: a move that fails after all puts them back.
    std::vector<std::pair<fs::path, bool>> moved;
    auto roll_back = [&] {
      for (auto it = moved.rbegin(); it != moved.rend(); ++it) {
        std::error_code ignored;
        if (it->second) {
          ::renameat2(AT_FDCWD, (staging_ / it->first).c_str(), AT_FDCWD,
                      (out_ / it->first).c_str(), RENAME_EXCHANGE);
        } else {
          fs::rename(out_ / it->first, staging_ / it->first, ignored);
        }
      }
    };
    for (const fs::path& f : files) {
      // A subfolder of outputs (the demo's render/) replaces the previous run's whole.
      if (fs::is_directory(staging_ / f, ec) && fs::is_directory(out_ / f, ec)) {
        fs::remove_all(out_ / f, ec);
      } else if (fs::is_directory(staging_ / f, ec) && fs::exists(out_ / f, ec)) {
        fs::remove(out_ / f, ec);
      }
      const bool had_previous = fs::is_regular_file(out_ / f, ec);
      MoveIntoPlace(staging_ / f, out_ / f, ec);
      if (ec) {
        roll_back();
        throw InputError((out_ / f).string(), 0, "",
                         "cannot move into place: " + ec.message() + " (nothing written)");
      }
      moved.emplace_back(f, had_previous && fs::exists(staging_ / f, ec));
    }
    for (const std::string& s : stale) {
      if (std::find(files.begin(), files.end(), fs::path(s)) != files.end()) continue;
      if (fs::is_regular_file(out_ / s, ec) && fs::remove(out_ / s, ec)) removed.push_back(s);
    }
    fs::remove_all(staging_, ec);  // with the previous run's files, swapped out
    committed_ = true;
    ReleaseTemporaryPath(staging_.string());
  });
  return removed;
}

std::string SafeFileName(std::string_view name) {
  std::string safe;
  for (const char c : name.substr(0, 64)) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '_' || (c == '.' && !safe.empty());
    safe += plain ? c : '_';
  }
  return safe.empty() ? "_" : safe;
}

void WriteOutputFile(const fs::path& path, std::string_view contents, const std::string& flag) {
  CheckOutputFile(path, flag);
  const fs::path staging = MakeStagingFolder(path, "partial");
  const fs::path tmp = staging / path.filename();
  std::error_code ec;
  try {
    WriteNewFile(tmp, contents, path.string());
    WithoutInterrupts([&] {
      MakeParents(path);
      fs::rename(tmp, path, ec);
      if (ec) throw InputError(path.string(), 0, "", "cannot move into place: " + ec.message());
    });
  } catch (...) {
    fs::remove_all(staging, ec);
    ReleaseTemporaryPath(staging.string());
    throw;
  }
  fs::remove_all(staging, ec);
  ReleaseTemporaryPath(staging.string());
}

}  // namespace crashlab::core

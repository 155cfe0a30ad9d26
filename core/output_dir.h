// Staged command outputs: a command's files are written into a staging folder
// beside --out and moved into place together when all of them are complete.
// A crash, an interrupt (SIGINT, SIGTERM, SIGHUP: core/interrupt.h) or a bad
// input never leaves a half-written, mixed or stale set of files behind, and
// --out never replaces what is not a regular file (a device, a directory).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace crashlab::core {

class OutputDir {
 public:
  // `out`: the output directory; `flag` names where it came from ("--out").
  // Throws InputError naming the flag when `out` is empty or exists and is not
  // a directory, and naming the folder when the staging folder beside it
  // cannot be made (a read-only parent, a parent that is a file).
  explicit OutputDir(std::filesystem::path out, std::string flag = "--out");
  // Removes the staging folder and all in it, unless committed.
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // Where a stage writes the output file `name` (inside the staging folder;
  // `name` may lie in a subfolder, "render/footage.mp4", made with Folder).
  std::filesystem::path Path(const std::string& name) const;
  // The staging folder's subfolder `name`, made if missing.
  std::filesystem::path Folder(const std::string& name) const;
  // Writes the output file `name` whole (not fsync'd; see WriteNewFile). Throws InputError
  // naming it when it cannot be written (a full disk).
  void Write(const std::string& name, std::string_view contents);
  // Moves every staged file into out() (made if missing), each by an atomic
  // rename over a previous run's file of the same name, and removes the
  // `stale` files of a previous run that the new set replaces (a
  // simulation_fit.json beside a reconstruction without one). Returns the
  // stale files that were there and are now gone. Throws InputError when a
  // file cannot be moved; the staging folder is then removed.
  std::vector<std::string> Commit(const std::vector<std::string>& stale = {});

  const std::filesystem::path& out() const { return out_; }

 private:
  std::filesystem::path out_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Throws InputError naming `flag` when `path` cannot be an output folder:
// empty, or an existing file, device or anything but a folder. No side effect.
void CheckOutputFolder(const std::filesystem::path& path, const std::string& flag = "--out");
// The same for an output file: empty, a folder, a device, anything that is
// not a regular file.
void CheckOutputFile(const std::filesystem::path& path, const std::string& flag = "--out");

// One output file (calibrate --out camera.yaml): written beside `path` and
// renamed into place. Throws InputError naming `flag` when `path` is empty, a
// directory or anything but a regular file, and naming `path` when it cannot
// be written.
void WriteOutputFile(const std::filesystem::path& path, std::string_view contents,
                     const std::string& flag = "--out");

// `name` (a vehicle's, a student's, a track's) made safe to be one file name
// inside an output folder: every byte but ASCII letters, digits, '-', '_'
// and '.' becomes '_', a leading '.' too (no "..", no hidden file, no '/'),
// at most 64 bytes; "_" for an empty name. Every place a name becomes a file
// name goes through here. Two names may map to one file name: callers that
// write one file per name check for that.
std::string SafeFileName(std::string_view name);

}  // namespace crashlab::core

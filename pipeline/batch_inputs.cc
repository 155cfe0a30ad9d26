// The inputs of a batch (pipeline/batch.h): a folder's clips or scenarios,
// or a CSV list with each row's own files and options.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "pipeline/batch.h"
#include "pipeline/batch_internal.h"

namespace crashlab::pipeline {
namespace fs = std::filesystem;
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool IsClipFile(const fs::path& p) {
  static const std::set<std::string> kExtensions = {".mp4",  ".mov", ".avi",  ".mkv", ".m4v",
                                                    ".webm", ".mpg", ".mpeg", ".trz"};
  return kExtensions.count(Lower(p.extension().string())) > 0;
}

bool IsScenarioFile(const fs::path& p) {
  const std::string e = Lower(p.extension().string());
  return e == ".yaml" || e == ".yml";
}

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// A clip's defaults from the flags.
BatchInput ClipInput(const BatchOptions& o, const std::string& id, const std::string& video) {
  BatchInput in;
  in.id = id;
  in.listed = video;
  in.track.video = video;
  in.track.vehicles = o.vehicles;
  in.track.camera = o.camera;
  in.track.trk_unit = o.trk_unit;
  in.track.mode = o.mode;
  in.simulation_fit = o.simulation_fit;
  return in;
}

// A folder's inputs: clip files and folders of a rendered clip (footage.mp4,
// with its camera.yaml and scenario.resolved.yaml where the flags give none),
// or with --simulate its scenario files; hidden entries and the output
// folder itself passed over.
std::vector<BatchInput> FolderInputs(const BatchOptions& o) {
  std::vector<fs::path> entries;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(o.input, ec)) {
    entries.push_back(e.path());
  }
  if (ec) throw core::InputError(o.input, 0, "", "cannot list the folder: " + ec.message());
  std::sort(entries.begin(), entries.end());
  std::vector<BatchInput> inputs;
  for (const fs::path& p : entries) {
    const std::string name = p.filename().string();
    if (name.empty() || name[0] == '.') continue;
    if (Exists(o.out) && fs::equivalent(p, o.out, ec)) continue;
    const std::string id = core::SafeFileName(p.stem().string());
    if (o.simulate) {
      if (!fs::is_regular_file(p, ec) || !IsScenarioFile(p)) continue;
      BatchInput in;
      in.id = id;
      in.listed = p.string();
      in.simulate = true;
      in.scenario = p.string();
      inputs.push_back(in);
    } else if (fs::is_directory(p, ec)) {
      if (!Exists(p / "footage.mp4") || Exists(p / "batch.json")) continue;
      BatchInput in = ClipInput(o, core::SafeFileName(name), (p / "footage.mp4").string());
      if (in.track.camera.empty() && Exists(p / "camera.yaml")) {
        in.track.camera = (p / "camera.yaml").string();
      }
      if (in.track.vehicles.empty() && Exists(p / "scenario.resolved.yaml")) {
        in.track.vehicles = (p / "scenario.resolved.yaml").string();
      }
      inputs.push_back(in);
    } else if (IsClipFile(p)) {
      inputs.push_back(ClipInput(o, id, p.string()));
    }
  }
  if (inputs.empty()) {
    throw core::InputError(o.input, 0, "",
                           o.simulate ? "holds no scenario (.yaml) to simulate"
                                      : "holds no clip: expected video files (.mp4, .mov, .avi, "
                                        ".mkv, .webm), Tracker bundles (.trz) or folders of a "
                                        "rendered clip (footage.mp4)");
  }
  return inputs;
}

// A path of a list, relative to the list's folder unless absolute.
std::string FromList(const fs::path& list, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (list.parent_path() / path).lexically_normal().string();
}

bool ParseYesNo(const std::string& text, const std::string& list, int line) {
  const std::string t = Lower(text);
  if (t == "yes" || t == "true" || t == "1") return true;
  if (t == "no" || t == "false" || t == "0") return false;
  throw core::InputError(list, line, "simulation_fit", "expected yes or no, got '" + text + "'");
}

// The row `row` of a list whose header is `header`.
BatchInput ListedInput(const BatchOptions& o, const core::CsvRow& header, const core::CsvRow& row) {
  const fs::path list(o.input);
  std::map<std::string, std::string> cell;
  for (std::size_t c = 0; c < header.fields.size() && c < row.fields.size(); ++c) {
    cell[header.fields[c]] = row.fields[c];
  }
  if (row.fields.size() != header.fields.size()) {
    throw core::InputError(o.input, row.line, "",
                           "expected " + std::to_string(header.fields.size()) +
                               " fields as in the header, got " +
                               std::to_string(row.fields.size()));
  }
  const std::string& clip = cell["clip"];
  const std::string& scenario = cell["scenario"];
  if (clip.empty() == scenario.empty()) {
    throw core::InputError(o.input, row.line, "clip",
                           "give a clip or a scenario in each row (one, not both)");
  }
  const std::string path = FromList(list, clip.empty() ? scenario : clip);
  std::string id = cell["id"].empty() ? fs::path(path).stem().string() : cell["id"];
  BatchInput in = ClipInput(o, core::SafeFileName(id), path);
  in.listed = o.input + ":" + std::to_string(row.line);
  if (!scenario.empty()) {
    in.simulate = true;
    in.scenario = path;
    in.track = {};
    return in;
  }
  if (!cell["vehicles"].empty()) in.track.vehicles = FromList(list, cell["vehicles"]);
  if (!cell["camera"].empty()) in.track.camera = FromList(list, cell["camera"]);
  if (!cell["trk"].empty()) in.track.trk = FromList(list, cell["trk"]);
  if (!cell["trk_unit"].empty()) in.track.trk_unit = cell["trk_unit"];
  if (!cell["trk_mass_unit"].empty()) in.track.trk_mass_unit = cell["trk_mass_unit"];
  if (!cell["mode"].empty()) in.track.mode = cell["mode"];
  if (!cell["fps"].empty()) {
    std::size_t used = 0;
    try {
      in.track.fps = std::stod(cell["fps"], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != cell["fps"].size()) {
      throw core::InputError(o.input, row.line, "fps",
                             "expected frames per second, got '" + cell["fps"] + "'");
    }
  }
  std::istringstream init(cell["init"]);
  for (std::string item; init >> item;) in.track.init.push_back(item);
  if (!cell["simulation_fit"].empty()) {
    in.simulation_fit = ParseYesNo(cell["simulation_fit"], o.input, row.line);
  }
  return in;
}

std::vector<BatchInput> ListInputs(const BatchOptions& o) {
  const std::string text = core::ReadInputFile(o.input, "batch list");
  core::CsvReadOptions read;
  read.trim = read.comments = true;
  read.max_rows = 100001;
  const std::vector<core::CsvRow> rows = core::ParseCsv(text, o.input, read);
  if (rows.empty()) throw core::InputError(o.input, 0, "", "empty: expected a header row");
  static const std::set<std::string> kColumns = {
      "clip",     "scenario",      "id",   "vehicles", "camera",         "trk",
      "trk_unit", "trk_mass_unit", "mode", "fps",      "simulation_fit", "init"};
  for (const std::string& c : rows[0].fields) {
    if (kColumns.count(c) == 0) {
      throw core::InputError(o.input, rows[0].line, c,
                             "unknown column '" + c +
                                 "': expected clip or scenario, and id, vehicles, camera, trk, "
                                 "trk_unit, trk_mass_unit, mode, fps, init, simulation_fit");
    }
  }
  if (core::CsvColumn(rows[0], "clip") < 0 && core::CsvColumn(rows[0], "scenario") < 0) {
    throw core::InputError(o.input, rows[0].line, "clip", "the header names no clip or scenario");
  }
  std::vector<BatchInput> inputs;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    inputs.push_back(ListedInput(o, rows[0], rows[r]));
  }
  if (inputs.empty()) throw core::InputError(o.input, 0, "", "lists no input under its header");
  return inputs;
}

// Throws core::InputError for what no run of the input can fix: options
// that contradict each other or are missing (a clip without its vehicles
// file), named by the list's line or the clip.
void CheckListed(const BatchInput& in, const BatchOptions& o, bool from_list) {
  if (in.simulate) return;
  TrackOptions t = in.track;
  t.out = o.out;
  try {
    t.Check();
  } catch (const core::InputError& e) {
    const std::size_t colon = in.listed.rfind(':');
    const int line = from_list ? std::stoi(in.listed.substr(colon + 1)) : 0;
    throw core::InputError(from_list ? o.input : "", line, e.field(),
                           e.message() + (from_list ? "" : " (for " + in.listed + ")"));
  }
}

}  // namespace

std::vector<BatchInput> BatchInputs(const BatchOptions& options) {
  options.Check();
  std::error_code ec;
  const bool list = fs::is_regular_file(options.input, ec);
  if (!list && !fs::is_directory(options.input, ec)) {
    throw core::InputError(options.input, 0, "",
                           "not found: expected a folder of clips or scenarios, or a CSV list");
  }
  if (list && options.simulate) {
    throw core::InputError("", 0, "--simulate",
                           "applies to a folder; a list names its scenarios in a 'scenario' "
                           "column");
  }
  std::vector<BatchInput> inputs = list ? ListInputs(options) : FolderInputs(options);
  std::map<std::string, std::string> seen;
  for (const BatchInput& in : inputs) {
    CheckListed(in, options, list);
    if (IsReservedBatchName(in.id)) {
      throw core::InputError(list ? options.input : in.listed, 0, "id",
                             "'" + in.id + "' is the name of a file of the batch folder itself");
    }
    const auto [it, fresh] = seen.emplace(in.id, in.listed);
    if (!fresh) {
      throw core::InputError(options.input, 0, "id",
                             "two inputs would share the sub-folder '" + in.id +
                                 "': " + it->second + " and " + in.listed +
                                 (list ? " (give one an 'id')" : " (rename one)"));
    }
  }
  return inputs;
}

}  // namespace crashlab::pipeline

// The report page of an output folder (report/report.h): the folder's kind,
// its files parsed, the key frames planned, the sections put together.
#include "report/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/estimate.h"
#include "core/scenario.h"
#include "report/sections.h"

namespace crashlab::report {
namespace {

using Builder = void (*)(const Folder&, HtmlPage&);

struct KindEntry {
  FolderKind kind;
  Builder sections;
};

void IdentifyPage(const Folder& f, HtmlPage& page) {
  WarningsSection(f, page);
  IdentifySection(f, page);
  FloorSection(f, page);
  SpeedSection(f, page);
  TrackingSection(f, page);
}

void ReconstructionPage(const Folder& f, HtmlPage& page) {
  SummarySection(f, page);
  WarningsSection(f, page);
  ResultsSection(f, page);
  SimulationFitSection(f, page);
  FloorSection(f, page);
  SpeedSection(f, page);
  ImpactSection(f, page);
  EventsSection(f, page);  // a demo's truth
  TrackingSection(f, page);
}

void TrackPage(const Folder& f, HtmlPage& page) {
  WarningsSection(f, page);
  FloorSection(f, page);
  SpeedSection(f, page);
  TrackingSection(f, page);
}

void BatchPage(const Folder& f, HtmlPage& page) { BatchSection(f, page); }

void SweepPage(const Folder& f, HtmlPage& page) { SweepSection(f, page); }

void HomeworkClassPage(const Folder& f, HtmlPage& page) { HomeworkClassSection(f, page); }

void HomeworkKeyPage(const Folder& f, HtmlPage& page) { HomeworkKeySection(f, page); }

void SimulationPage(const Folder& f, HtmlPage& page) {
  SummarySection(f, page);
  WarningsSection(f, page);
  EventsSection(f, page);
  FloorSection(f, page);
  SpeedSection(f, page);
  ImpactSection(f, page);
}

// Most specific first: a folder is the first kind whose files it all holds.
// A new kind is one entry here (its files, its page).
const std::vector<KindEntry>& Kinds() {
  static const std::vector<KindEntry> kinds = {
      {{"batch",
        {"batch.csv", "batch.json"},
        "many clips or scenarios, one row each (crashlab batch, merge)"},
       &BatchPage},
      {{"sweep",
        {"sweep.csv", "sweep.json"},
        "a Monte Carlo over a scenario's inputs, one row per draw (crashlab sweep, merge)"},
       &SweepPage},
      {{"homework check",
        {"summary.json", "grades.csv"},
        "a class's answers graded (crashlab homework check)"},
       &HomeworkClassPage},
      {{"homework make",
        {"key.json", "key.csv"},
        "an assignment and its key (crashlab homework make)"},
       &HomeworkKeyPage},
      {{"identify", {"identify.json"}, "which program the robot runs (crashlab identify)"},
       &IdentifyPage},
      {{"reconstruct",
        {"reconstruction.json", "tracks.csv"},
        "footage tracked and the collision reconstructed (crashlab reconstruct, demo)"},
       &ReconstructionPage},
      {{"fit", {"reconstruction.json"}, "tracks fitted (crashlab fit)"}, &ReconstructionPage},
      {{"track", {"tracks.csv", "tracks.json"}, "footage tracked (crashlab track)"}, &TrackPage},
      {{"simulate",
        {"trajectory.csv", "events.json"},
        "a simulated scenario (crashlab simulate, render)"},
       &SimulationPage},
  };
  return kinds;
}

const KindEntry& EntryOf(const std::set<std::string>& present, const std::string& folder) {
  for (const KindEntry& e : Kinds()) {
    const bool all = std::all_of(e.kind.marker_files.begin(), e.kind.marker_files.end(),
                                 [&](const std::string& f) { return present.count(f) > 0; });
    if (all) return e;
  }
  std::string expected;
  for (const KindEntry& e : Kinds()) {
    std::string files;
    for (const std::string& f : e.kind.marker_files) files += (files.empty() ? "" : " + ") + f;
    expected += (expected.empty() ? "" : "; ") + files + " (" + e.kind.name + ")";
  }
  throw core::InputError(folder, 0, "",
                         "not an output folder of crashlab: expected one of " + expected);
}

std::set<std::string> Present(const FolderContents& contents) {
  std::set<std::string> present;
  for (const auto& [name, text] : contents.files) present.insert(name);
  return present;
}

std::optional<JsonNode> JsonOf(const FolderContents& c, const std::string& name) {
  const auto it = c.files.find(name);
  if (it == c.files.end()) return std::nullopt;
  return JsonNode::Parse(it->second, name);
}

std::vector<VehiclePath> PathsOfFile(const FolderContents& c, const std::string& name) {
  const auto it = c.files.find(name);
  if (it == c.files.end()) return {};
  return PathsOf(CsvTable::Parse(it->second, name));
}

void AddNames(std::vector<std::string>& names, const std::vector<VehiclePath>& paths) {
  for (const VehiclePath& p : paths) {
    if (std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
  }
}

// An estimate {value, sigma, interval_95} (docs/formats.md): throws naming
// the field where it is not one.
void CheckEstimate(const JsonNode& e) {
  e["value"].Number();
  e["sigma"].NumberOrNull();
  if (e.Has("interval_95")) {
    e["interval_95"].At(0).Number();
    e["interval_95"].At(1).Number();
  }
}

// Touches every field of reconstruction.json the page reads in every case, so
// a file without them is named at its first missing field, not shown half.
void CheckReconstruction(const JsonNode& rec) {
  const JsonNode vehicles = rec["vehicles"];
  const bool impact = !rec["impact"].IsNull();
  rec["warnings"].Size();
  for (const std::string& name : vehicles.Keys()) {
    const JsonNode v = vehicles[name];
    v["mass_kg"].Number();
    if (v.Has("not_fitted")) continue;  // the kinematic windows could not be fitted
    v["model"].String();
    const std::vector<const char*> keys =
        impact ? std::vector<const char*>{"initial", "pre_impact", "post_impact"}
               : std::vector<const char*>{"start", "end"};
    for (const char* key : keys) {
      const JsonNode s = v[key];
      s["t_s"].Number();
      for (const char* field : {"x_m", "y_m", "speed_mps", "vx_mps", "vy_mps"}) {
        CheckEstimate(s[field]);
      }
      if (!s["heading_deg"].IsNull()) CheckEstimate(s["heading_deg"]);
      s["model"].String();
    }
  }
}

}  // namespace

const std::vector<std::string>& KnownFiles() {
  static const std::vector<std::string> files = {"reconstruction.json",
                                                 "simulation_fit.json",
                                                 "tracks.json",
                                                 "tracks.csv",
                                                 "identify.json",
                                                 "events.json",
                                                 "trajectory.csv",
                                                 "scenario.resolved.yaml",
                                                 "render/events.json",
                                                 "render/trajectory.csv",
                                                 "render/scenario.resolved.yaml",
                                                 "summary.json",
                                                 "grades.csv",
                                                 "key.json",
                                                 "key.csv",
                                                 "batch.csv",
                                                 "batch.json",
                                                 "sweep.csv",
                                                 "sweep.json"};
  return files;
}

const std::vector<FolderKind>& FolderKinds() {
  static const std::vector<FolderKind> kinds = [] {
    std::vector<FolderKind> k;
    for (const KindEntry& e : Kinds()) k.push_back(e.kind);
    return k;
  }();
  return kinds;
}

const FolderKind& DetectFolderKind(const std::set<std::string>& present,
                                   const std::string& folder) {
  return EntryOf(present, folder).kind;
}

std::vector<VehiclePath> PathsOf(const CsvTable& table) {
  const int t = table.RequireColumn("t_s"), name = table.RequireColumn("vehicle");
  const int x = table.RequireColumn("x_m"), y = table.RequireColumn("y_m");
  const int vx = table.Column("vx_mps"), vy = table.Column("vy_mps");
  const int heading = table.Column("heading_deg"), frame = table.Column("frame");
  const int u = table.Column("u_px"), v = table.Column("v_px");
  std::vector<VehiclePath> paths;
  for (std::size_t r = 0; r < table.Rows(); ++r) {
    const std::string& n = table.Text(r, name);
    auto it =
        std::find_if(paths.begin(), paths.end(), [&](const VehiclePath& p) { return p.name == n; });
    if (it == paths.end()) {
      paths.push_back({});
      paths.back().name = n;
      it = paths.end() - 1;
    }
    const double nan = std::nan("");
    it->t_s.push_back(table.Number(r, t));
    it->x_m.push_back(table.Number(r, x));
    it->y_m.push_back(table.Number(r, y));
    it->vx_mps.push_back(vx >= 0 ? table.Number(r, vx) : nan);
    it->vy_mps.push_back(vy >= 0 ? table.Number(r, vy) : nan);
    it->heading_deg.push_back(heading >= 0 ? table.Number(r, heading) : nan);
    const double fr = frame >= 0 ? table.Number(r, frame) : nan;
    it->frame.push_back(std::isfinite(fr) ? static_cast<int>(fr) : -1);
    it->u_px.push_back(u >= 0 ? table.Number(r, u) : nan);
    it->v_px.push_back(v >= 0 ? table.Number(r, v) : nan);
  }
  return paths;
}

Folder ParseFolder(const FolderContents& c, const std::string& kind) {
  Folder f;
  f.name = c.folder_name;
  f.kind = kind;
  f.reconstruction = JsonOf(c, "reconstruction.json");
  f.simulation_fit = JsonOf(c, "simulation_fit.json");
  f.tracks_json = JsonOf(c, "tracks.json");
  f.identify = JsonOf(c, "identify.json");
  f.events = JsonOf(c, "events.json");
  f.truth_events = JsonOf(c, "render/events.json");
  f.tracked = PathsOfFile(c, "tracks.csv");
  f.simulated = PathsOfFile(c, "trajectory.csv");
  f.truth = PathsOfFile(c, "render/trajectory.csv");
  f.homework_summary = JsonOf(c, "summary.json");
  f.batch_manifest = JsonOf(c, "batch.json");
  f.sweep_manifest = JsonOf(c, "sweep.json");
  for (auto [name, table] : {std::pair{"grades.csv", &f.grades},
                             {"key.csv", &f.homework_key},
                             {"batch.csv", &f.batch},
                             {"sweep.csv", &f.sweep}}) {
    const auto it = c.files.find(name);
    if (it != c.files.end()) *table = CsvTable::Parse(it->second, name);
  }
  for (const char* name : {"scenario.resolved.yaml", "render/scenario.resolved.yaml"}) {
    const auto it = c.files.find(name);
    if (it == c.files.end() || !f.masses_kg.empty()) continue;
    for (const auto& v : core::ParseScenario(it->second, name).vehicles) {
      f.masses_kg.emplace_back(v.name, v.mass_kg);
      if (v.body == core::BodyKind::kRobot && v.controller.kind == core::ControllerKind::kNone) {
        f.fixed_pwm.emplace_back(v.name, v.controller.pwm);
      }
    }
  }
  AddNames(f.names, f.tracked);
  AddNames(f.names, f.simulated);
  AddNames(f.names, f.truth);
  if (f.reconstruction) {
    CheckReconstruction(*f.reconstruction);
    for (const std::string& n : (*f.reconstruction)["vehicles"].Keys()) {
      if (std::find(f.names.begin(), f.names.end(), n) == f.names.end()) f.names.push_back(n);
    }
  }
  return f;
}

std::array<unsigned char, 3> Folder::Rgb(const std::string& vehicle) const {
  struct Named {
    const char* name;
    std::array<unsigned char, 3> rgb;
  };
  static const Named kNamed[] = {
      {"red", {214, 39, 40}},     {"blue", {31, 119, 180}},    {"green", {44, 160, 44}},
      {"orange", {255, 127, 14}}, {"purple", {148, 103, 189}}, {"yellow", {188, 189, 34}},
      {"black", {40, 40, 40}},    {"cyan", {23, 190, 207}},    {"magenta", {227, 119, 194}}};
  std::string lower = vehicle;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  for (const Named& n : kNamed) {
    if (lower.find(n.name) != std::string::npos) return n.rgb;
  }
  static const std::array<unsigned char, 3> kPalette[] = {{31, 119, 180}, {214, 39, 40},
                                                          {44, 160, 44},  {148, 103, 189},
                                                          {140, 86, 75},  {127, 127, 127}};
  const auto it = std::find(names.begin(), names.end(), vehicle);
  const std::size_t i = it == names.end() ? 0 : static_cast<std::size_t>(it - names.begin());
  return kPalette[i % (sizeof kPalette / sizeof kPalette[0])];
}

std::string Folder::Color(const std::string& vehicle) const {
  const auto rgb = Rgb(vehicle);
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}

std::vector<std::pair<std::string, JsonNode>> FittedStates(const JsonNode& vehicle) {
  std::vector<std::pair<std::string, JsonNode>> states;
  for (const char* key : {"initial", "pre_impact", "post_impact", "start", "end"}) {
    if (vehicle.Has(key)) states.emplace_back(key, vehicle[key]);
  }
  return states;
}

JsonNode WindowImpact(const JsonNode& impact) {
  return impact.Has("window_average") ? impact["window_average"] : impact;
}

std::string WithSigma(double value, const JsonNode& sigma, int decimals) {
  return core::FormatEstimate(core::MakeEstimate(value, sigma.NumberOrNull(), 0.0), 1.0, decimals);
}

std::string ReportHtml(const FolderContents& contents) {
  const KindEntry& entry = EntryOf(Present(contents), contents.folder_name);
  const Folder folder = ParseFolder(contents, entry.kind.name);
  HtmlPage page("crashlab report: " + contents.folder_name);
  page.Paragraph("Folder kind: " + entry.kind.name + " (" + entry.kind.description +
                 "). Every number below is from a file of this folder; hover over a table cell "
                 "or a plotted item to see the file and field it comes from.");
  std::vector<std::string> read;
  for (const auto& [name, text] : contents.files) read.push_back(name);
  page.Paragraph("Files read: " + [&] {
    std::string s;
    for (const std::string& r : read) s += (s.empty() ? "" : ", ") + r;
    return s;
  }() + ".");
  page.List(contents.notes, "warnings");
  entry.sections(folder, page);
  if (!contents.key_frames.empty()) {
    page.Heading("Key frames");
    page.Paragraph(
        "Frames of the footage with the tracked marks drawn in: each vehicle's "
        "position in the image (tracks.csv u_px, v_px) and the path it took up to "
        "that frame.");
    for (const KeyFrame& k : contents.key_frames) page.Jpeg(k.jpeg, k.caption, k.source);
  }
  return page.Render();
}

}  // namespace crashlab::report

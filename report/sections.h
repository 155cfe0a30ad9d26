// The sections of a report page, internal to report/: the folder's files
// parsed once (Folder), and one function per section, each adding nothing
// when the folder lacks what it shows. plots.cc: the floor, speed and impact
// plots; tables.cc: results, simulation fit, events, hypotheses (with
// identify_figure.cc), tracking, warnings.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "report/html.h"
#include "report/report.h"
#include "report/source.h"
#include "report/svg.h"

namespace crashlab::report {

// One vehicle's rows of a tracks.csv or trajectory.csv, in time order; x and
// y NaN where the vehicle was not found; vx, vy only from a trajectory.
struct VehiclePath {
  std::string name;
  std::vector<double> t_s, x_m, y_m, vx_mps, vy_mps, heading_deg;
  std::vector<int> frame;
  std::vector<double> u_px, v_px;
};

// The rows of `table` by vehicle (in order of first appearance). Throws
// core::InputError naming the file and column for a missing t_s, vehicle,
// x_m or y_m, or a field that is not a number.
std::vector<VehiclePath> PathsOf(const CsvTable& table);

struct Folder {
  std::string name;
  std::string kind;
  std::optional<JsonNode> reconstruction, simulation_fit, tracks_json, identify, events;
  std::optional<JsonNode> truth_events;                   // a demo's render/events.json
  std::vector<VehiclePath> tracked;                       // tracks.csv
  std::vector<VehiclePath> simulated;                     // trajectory.csv
  std::vector<VehiclePath> truth;                         // a demo's render/trajectory.csv
  std::optional<JsonNode> homework_summary;               // homework check: summary.json
  std::optional<CsvTable> grades;                         // homework check: grades.csv
  std::optional<CsvTable> homework_key;                   // homework make: key.csv
  std::optional<CsvTable> batch;                          // batch: batch.csv
  std::optional<JsonNode> batch_manifest;                 // batch: batch.json
  std::optional<CsvTable> sweep;                          // sweep: sweep.csv
  std::optional<JsonNode> sweep_manifest;                 // sweep: sweep.json
  std::vector<std::pair<std::string, double>> masses_kg;  // scenario.resolved.yaml
  // Robots driven at a constant PWM (controller none; `pwm: auto` resolved
  // to the PWM it solved): scenario.resolved.yaml.
  std::vector<std::pair<std::string, int>> fixed_pwm;
  std::vector<std::string> names;  // every vehicle, in the order first seen

  // A vehicle's colour: its name's where it names one (red, blue...), else
  // one of a fixed palette by its place in `names`.
  std::array<unsigned char, 3> Rgb(const std::string& vehicle) const;
  std::string Color(const std::string& vehicle) const;
};

// Throws core::InputError naming the file (and line, field) that is not
// what its name says.
Folder ParseFolder(const FolderContents& contents, const std::string& kind);

// The fitted states of a reconstruction.json vehicle: initial, pre_impact,
// post_impact (with an impact) or start, end (without), those present.
std::vector<std::pair<std::string, JsonNode>> FittedStates(const JsonNode& vehicle);
// The impact block that holds the windows' numbers (point_m, normal,
// momenta): `impact` itself, or its window_average with simulation in the loop.
JsonNode WindowImpact(const JsonNode& impact);

// "0.4323 ± 0.0013" from a value and a sigma node (null: "σ n/a"), as
// core::FormatEstimate writes every estimate: sigma to two significant
// figures, the value to its place; `decimals` >= 0 fixes both instead.
std::string WithSigma(double value, const JsonNode& sigma, int decimals = -1);

// summary.cc: the question and its answer in a sentence, the bodies' mass,
// speed, momentum and kinetic energy before and after with their totals, and
// the momentum diagram; nothing without a collision.
void SummarySection(const Folder& f, HtmlPage& page);

// plots.cc
// A path's positions, the rows where the vehicle was not found left out.
std::vector<Point> FloorPoints(const VehiclePath& p);
void FloorSection(const Folder& f, HtmlPage& page);
void SpeedSection(const Folder& f, HtmlPage& page);
void ImpactSection(const Folder& f, HtmlPage& page);

// tables.cc
void WarningsSection(const Folder& f, HtmlPage& page);
void ResultsSection(const Folder& f, HtmlPage& page);
void SimulationFitSection(const Folder& f, HtmlPage& page);
void EventsSection(const Folder& f, HtmlPage& page);
void IdentifySection(const Folder& f, HtmlPage& page);

// identify_figure.cc, for IdentifySection: a vehicle of identify.json's
// answer in a sentence (its best hypothesis' rms residual and the nearest
// rival's, or the ties), and the floor with the lamps, its track and each
// hypothesis' predicted path (nothing without lamps or paths).
void IdentifyAnswer(const JsonNode& vehicle, HtmlPage& page);
void IdentifyFigure(const Folder& f, const JsonNode& vehicle, HtmlPage& page);
void TrackingSection(const Folder& f, HtmlPage& page);

// batch.cc
void BatchSection(const Folder& f, HtmlPage& page);

// sweep.cc
void SweepSection(const Folder& f, HtmlPage& page);

// homework.cc
void HomeworkClassSection(const Folder& f, HtmlPage& page);
void HomeworkKeySection(const Folder& f, HtmlPage& page);

}  // namespace crashlab::report

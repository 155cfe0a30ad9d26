// What homework make and check share (pipeline/homework.h): CSV, the
// questions and their quantities, a collision's outcome and the key values
// it gives, and fitting a Tracker project's marks.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.h"
#include "estimation/reconstruction.h"
#include "homework/grading.h"
#include "homework/outcome.h"

namespace crashlab::pipeline::hw {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------- CSV
struct CsvRow {
  int line = 0;  // 1-based
  std::vector<std::string> fields;
};
// RFC 4180 CSV (quoted fields, "" for a quote, CRLF or LF). Throws
// core::InputError naming `source` and the line for text that is not UTF-8,
// an unterminated quote, or more than `max_rows` rows.
std::vector<CsvRow> ParseCsv(const std::string& text, const std::string& source,
                             std::size_t max_rows = 100000);
// The index of column `name` in `header`, or -1.
int ColumnOf(const CsvRow& header, const std::string& name);
// A field written for CSV: quoted where needed; a text a spreadsheet would
// run as a formula (starting = + @, or - not followed by a digit or a point)
// is prefixed with a quote mark.
std::string CsvField(const std::string& value);
std::string CsvLine(const std::vector<std::string>& fields);

// ---------------------------------------------------------------- questions
struct Question {
  std::string id;
  std::string text;
  std::string quantity;  // "car2.velocity_after", "energy_lost", ...
  std::string unit;      // the question's unit (homework::FindUnit name)
  homework::Dimension dimension = homework::Dimension::kSpeed;
  homework::GradingRule rule;
  double points = 1.0;
  int line = 0;
};

Json QuestionJson(const Question& q);
// Throws core::InputError naming `source` and the field for a bad entry.
Question QuestionFromJson(const Json& j, const std::string& source, const std::string& field);
Json KeyValueJson(const homework::KeyValue& k);
homework::KeyValue KeyValueFromJson(const Json& j, const std::string& source,
                                    const std::string& field);

// ---------------------------------------------------------------- outcomes
using homework::BodyOutcome;
using homework::Outcome;
using homework::QuantityDimension;
using homework::Valued;
// The key value of question `q` in `outcome` (homework::Evaluate).
inline std::optional<homework::KeyValue> Evaluate(const Outcome& outcome, const Question& q,
                                                  std::string* why) {
  return homework::Evaluate(outcome, q.quantity, q.unit, why);
}
// The reconstruction's impact as an outcome. Throws core::InputError naming
// `source` when it found no impact.
Outcome OutcomeFromReconstruction(const estimation::Reconstruction& r, const std::string& source);

// ---------------------------------------------------------------- clips
struct ClipInfo {
  std::string trk_unit;  // the length unit of a project that names none
  std::vector<std::pair<std::string, std::string>> tracks;  // vehicle name, .trk track name
  std::vector<core::VehicleSpec> vehicles;
  // The impact time crashlab found in the teacher's marks: where a student's
  // marks show no contact (a wrong scale puts the pucks metres apart), each
  // track is fitted either side of it instead.
  std::optional<double> impact_t_s;
};
// The marks of a Tracker project (its text) fitted: the collision they
// imply (or, without a contact in them, the motion either side of
// clip.impact_t_s). A track missing by name is taken by its place among the
// point-mass tracks. Throws core::InputError naming `source` for a project that is not
// one, has too few marks, or no collision in them.
Outcome OutcomeFromTrk(const std::string& text, const std::string& source, const ClipInfo& clip);
Json ClipJson(const ClipInfo& clip);
ClipInfo ClipFromJson(const Json& j, const std::string& source);

// FNV-1a, 64 bits: the variant's seed from the spec's seed and the student id.
std::uint64_t VariantSeed(std::uint64_t spec_seed, const std::string& student);

}  // namespace crashlab::pipeline::hw

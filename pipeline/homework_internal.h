// What homework make and check share (pipeline/homework.h): CSV, the
// questions and their quantities, a collision's outcome and the key values
// it gives, and fitting a Tracker project's marks.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/csv.h"
#include "core/scenario.h"
#include "estimation/reconstruction.h"
#include "homework/grading.h"
#include "homework/outcome.h"

namespace crashlab::pipeline::hw {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------- CSV
// core/csv.h's: a class's files are read with the formula guard undone
// (core::CsvReadOptions::unguard_formulas) and written with it.
using core::CsvLine;
using core::CsvRow;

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

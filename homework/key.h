// The homework key's parts (docs/homework.md): the questions and the
// quantities they ask, a key value as key.json holds it, the clip block that
// grades a student's Tracker project, and each student's variant seed.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.h"
#include "homework/grading.h"
#include "homework/outcome.h"

namespace crashlab::homework {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------- questions
struct Question {
  std::string id;
  std::string text;
  std::string quantity;  // "car2.velocity_after", "energy_lost", ...
  std::string unit;      // the question's unit (FindUnit name)
  Dimension dimension = Dimension::kSpeed;
  GradingRule rule;
  double points = 1.0;
  int line = 0;
};

Json QuestionJson(const Question& q);
// Throws core::InputError naming `source` and the field for a bad entry.
Question QuestionFromJson(const Json& j, const std::string& source, const std::string& field);
Json KeyValueJson(const KeyValue& k);
KeyValue KeyValueFromJson(const Json& j, const std::string& source, const std::string& field);

// The key value of question `q` in `outcome` (Evaluate by quantity).
inline std::optional<KeyValue> Evaluate(const Outcome& outcome, const Question& q,
                                        std::string* why) {
  return Evaluate(outcome, q.quantity, q.unit, why);
}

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
Json ClipJson(const ClipInfo& clip);
// Throws core::InputError naming `source` for a block that is not a clip's.
ClipInfo ClipFromJson(const Json& j, const std::string& source);

// FNV-1a, 64 bits: the variant's seed from the spec's seed and the student id.
std::uint64_t VariantSeed(std::uint64_t spec_seed, const std::string& student);

}  // namespace crashlab::homework

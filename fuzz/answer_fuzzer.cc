// libFuzzer: a student's answer, read and graded (homework/grading.h) against
// a key of each dimension. An answer is untrusted text that GradeAnswer must
// grade without throwing anything, and whose credit stays in [0, 1].
#include <cmath>
#include <cstdlib>

#include "fuzz/fuzz_util.h"
#include "homework/grading.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab::homework;
  if (size == 0) return 0;
  // The first byte picks the key, the rest is the answer.
  const Dimension dimensions[] = {Dimension::kSpeed,  Dimension::kAngle,
                                  Dimension::kEnergy, Dimension::kMomentum,
                                  Dimension::kText,   Dimension::kDimensionless};
  const char* units[] = {"m/s", "deg", "J", "kg m/s", "", ""};
  const int d = data[0] % 6;
  KeyValue key;
  key.dimension = dimensions[d];
  key.unit = units[d];
  key.value_si = 0.4245;
  key.text = "love";
  if (data[0] & 0x40) key.heading_rad = -2.5;
  if (data[0] & 0x80) key.sigma_si = 0.01;
  key.slips.push_back({"one-body", "one body only", 0.3});
  GradingRule rule;
  rule.rtol = 0.02;
  rule.sigma_k = 3.0;
  rule.partial = {{2.0, 0.5}};
  const std::string text = crashlab::fuzz::Text(data + 1, size - 1);
  const Grade g = GradeAnswer(text, key, rule, 0.001);
  if (!(g.credit >= 0.0 && g.credit <= 1.0)) std::abort();
  if (g.answer_si && !std::isfinite(*g.answer_si)) std::abort();
  // The key's own text is always full credit.
  if (GradeAnswer(KeyAnswerText(key), key, rule).credit != 1.0) std::abort();
  return 0;
}

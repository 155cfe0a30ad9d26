// The grading unit (homework/grading.h): answers read, units, rules, bands and
// the slips that explain wrong answers.
#include "homework/grading.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "homework/key.h"
#include "homework/outcome.h"

namespace crashlab::homework {
namespace {

constexpr double kDeg = M_PI / 180.0;

KeyValue Speed(double v, const char* unit = "m/s") {
  KeyValue k;
  k.dimension = Dimension::kSpeed;
  k.value_si = v;
  k.unit = unit;
  return k;
}

GradingRule Rtol(double r) {
  GradingRule g;
  g.rtol = r;
  return g;
}

TEST(HomeworkAnswer, ReadsNumbersUnitsHeadingsAndWords) {
  auto a = ParseAnswer("0.42");
  ASSERT_TRUE(a);
  EXPECT_DOUBLE_EQ(a->number.value, 0.42);
  EXPECT_FALSE(a->unit);
  EXPECT_EQ(a->number.significant_figures, 2);
  a = ParseAnswer(" 42 cm/s ");
  ASSERT_TRUE(a && a->unit);
  EXPECT_EQ(a->unit->name, "cm/s");
  a = ParseAnswer("car2: 12.0 m/s at 53 deg");
  ASSERT_TRUE(a && a->heading);
  EXPECT_EQ(a->label, "car2");
  EXPECT_EQ(a->number.significant_figures, 3);
  EXPECT_DOUBLE_EQ(a->heading->value, 53.0);
  a = ParseAnswer("controller: Love");
  ASSERT_TRUE(a && a->is_text);
  EXPECT_EQ(a->text, "love");
  a = ParseAnswer("0.0143 kg  m/s");
  ASSERT_TRUE(a && a->unit);
  EXPECT_EQ(a->unit->dimension, Dimension::kMomentum);
  EXPECT_EQ(ParseAnswer("1200")->number.significant_figures, 2);
  EXPECT_EQ(ParseAnswer("1200.")->number.significant_figures, 4);
  std::string why;
  EXPECT_FALSE(ParseAnswer("", &why));
  EXPECT_FALSE(ParseAnswer("3 furlongs", &why));
  EXPECT_NE(why.find("furlongs"), std::string::npos);
  EXPECT_FALSE(ParseAnswer("1e999"));
  EXPECT_FALSE(ParseAnswer(std::string("0.4\x01", 4)));
  EXPECT_FALSE(ParseAnswer(std::string(300, '1')));
  EXPECT_FALSE(ParseAnswer("12 m/s at 5 m"));
}

TEST(HomeworkGrade, UnitsConvertAndWrongDimensionsAreSaid) {
  EXPECT_EQ(GradeAnswer("42 cm/s", Speed(0.42), Rtol(0.01)).credit, 1.0);
  EXPECT_EQ(GradeAnswer("0.42", Speed(0.42), Rtol(0.01)).credit, 1.0);
  const Grade g = GradeAnswer("0.42 m", Speed(0.42), Rtol(0.01));
  EXPECT_EQ(g.credit, 0.0);
  EXPECT_NE(g.feedback.find("units"), std::string::npos) << g.feedback;
  const Grade cm = GradeAnswer("42", Speed(0.42), Rtol(0.01));  // cm/s written as m/s
  EXPECT_EQ(cm.credit, 0.0);
  EXPECT_EQ(cm.slip, "units");
  EXPECT_NE(cm.feedback.find("units"), std::string::npos) << cm.feedback;
}

TEST(HomeworkGrade, ToleranceEdgesAndBands) {
  GradingRule r = Rtol(0.02);
  r.partial = {{2.0, 0.5}, {5.0, 0.25}};
  const KeyValue k = Speed(1.0);
  EXPECT_EQ(GradeAnswer("1.0199", k, r).credit, 1.0);
  EXPECT_EQ(GradeAnswer("1.0201", k, r).credit, 0.5);
  EXPECT_EQ(GradeAnswer("0.9601", k, r).credit, 0.5);
  EXPECT_EQ(GradeAnswer("0.95", k, r).credit, 0.25);
  EXPECT_EQ(GradeAnswer("1.2", k, r).credit, 0.0);
  GradingRule s;
  s.sigfigs = 3;  // key 0.4245: half a unit in the third figure, 0.0005
  EXPECT_DOUBLE_EQ(Tolerance(Speed(0.4245), s), 0.0005);
  EXPECT_EQ(GradeAnswer("0.4249", Speed(0.4245), s).credit, 1.0);
  EXPECT_EQ(GradeAnswer("0.4251", Speed(0.4245), s).credit, 0.0);
  GradingRule sigma;
  sigma.sigma_k = 3.0;
  KeyValue ks = Speed(0.5);
  ks.sigma_si = 0.01;
  EXPECT_EQ(GradeAnswer("0.529", ks, sigma).credit, 1.0);
  EXPECT_EQ(GradeAnswer("0.531", ks, sigma).credit, 0.0);
  EXPECT_EQ(GradeAnswer("0.531", ks, sigma, 0.01).credit, 1.0);  // the answer's own sigma
}

TEST(HomeworkGrade, SlipsAreNamed) {
  KeyValue h;
  h.dimension = Dimension::kAngle;
  h.unit = "deg";
  h.value_si = 37.0 * kDeg;
  GradingRule a;
  a.atol_si = 1.0 * kDeg;
  EXPECT_EQ(GradeAnswer("53", h, a).slip, "from-north");
  EXPECT_EQ(GradeAnswer("-37 deg", h, a).slip, "sign");
  EXPECT_EQ(GradeAnswer("0.6458", h, a).slip, "deg-rad");
  EXPECT_EQ(GradeAnswer("0.6458 rad", h, a).credit, 1.0);
  KeyValue e;
  e.dimension = Dimension::kEnergy;
  e.unit = "J";
  e.value_si = 0.05;
  e.slips.push_back({"v-not-squared", "kinetic energy with the speed not squared", 0.125});
  EXPECT_EQ(GradeAnswer("0.125 J", e, Rtol(0.01)).slip, "v-not-squared");
  EXPECT_EQ(GradeAnswer("0.1 J", e, Rtol(0.01)).slip, "half");
  EXPECT_EQ(GradeAnswer("-0.05 J", e, Rtol(0.01)).slip, "sign");
  EXPECT_EQ(GradeAnswer("0.07 J", e, Rtol(0.01)).slip, "");
  KeyValue v = Speed(12.0);
  v.heading_rad = 53.0 * kDeg;
  EXPECT_EQ(GradeAnswer("12.0 m/s at 53 deg", v, Rtol(0.02)).credit, 1.0);
  const Grade north = GradeAnswer("12.0 m/s at 37 deg", v, Rtol(0.02));
  EXPECT_EQ(north.credit, 0.0);
  EXPECT_EQ(north.slip, "from-north");
  EXPECT_EQ(GradeAnswer("12.0 m/s", v, Rtol(0.02)).credit, 0.0);
}

TEST(HomeworkGrade, KeyTextGetsFullCreditAndWordsCompare) {
  KeyValue v = Speed(0.123456789012);
  v.heading_rad = -2.5;
  GradingRule tight;
  tight.sigma_k = 2.0;  // sigma 0: only round-off is tolerated
  tight.heading_atol_rad = 0.0;
  EXPECT_EQ(GradeAnswer(KeyAnswerText(v), v, tight).credit, 1.0) << KeyAnswerText(v);
  KeyValue w;
  w.dimension = Dimension::kText;
  w.text = "love";
  EXPECT_EQ(GradeAnswer("controller: love", w, Rtol(0)).credit, 1.0);
  EXPECT_EQ(GradeAnswer("fear", w, Rtol(0)).credit, 0.0);
  EXPECT_EQ(GradeAnswer("0.3", w, Rtol(0)).credit, 0.0);
}

TEST(HomeworkGrade, RulesAreChecked) {
  GradingRule none;
  EXPECT_THROW(none.Check("spec.yaml", 3, "questions[0].rule"), core::InputError);
  GradingRule bands = Rtol(0.1);
  bands.partial = {{3.0, 0.5}, {2.0, 0.25}};
  try {
    bands.Check("spec.yaml", 7, "questions[1].rule");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "questions[1].rule.partial[1].within");
    EXPECT_EQ(e.line(), 7);
  }
  EXPECT_NO_THROW(Rtol(0.1).Check("s", 1, "r"));
}

TEST(HomeworkOutcome, QuantitiesAndTheirSlips) {
  Outcome o;  // 2 kg east at 3 m/s meets 1 kg north at 4 m/s; they stick
  o.bodies.push_back({"a", 2.0, 3.0, 0.0, 2.0, 4.0 / 3.0});
  o.bodies.push_back({"b", 1.0, 0.0, 4.0, 2.0, 4.0 / 3.0});
  o.bodies[0].speed_before_sigma = 0.1;
  std::string why;
  const auto p = Evaluate(o, "momentum_before", "", &why);
  ASSERT_TRUE(p) << why;
  EXPECT_DOUBLE_EQ(p->value_si, std::hypot(6.0, 4.0));
  EXPECT_EQ(p->unit, "kg m/s");
  EXPECT_DOUBLE_EQ(*p->sigma_si, 0.2);
  GradingRule r;
  r.rtol = 0.01;
  EXPECT_EQ(GradeAnswer("6 kg m/s", *p, r).slip, "one-body");
  EXPECT_EQ(GradeAnswer("10", *p, r).slip, "magnitudes-added");
  const auto v = Evaluate(o, "a.velocity_after", "km/h", &why);
  ASSERT_TRUE(v && v->heading_rad);
  EXPECT_NEAR(*v->heading_rad, std::atan2(4.0 / 3.0, 2.0), 1e-12);
  EXPECT_EQ(GradeAnswer(KeyAnswerText(*v), *v, r).credit, 1.0) << KeyAnswerText(*v);
  const auto lost = Evaluate(o, "energy_lost", "J", &why);
  ASSERT_TRUE(lost);
  EXPECT_NEAR(lost->value_si, 9.0 + 8.0 - 0.5 * 3.0 * (4.0 + 16.0 / 9.0), 1e-12);
  EXPECT_FALSE(Evaluate(o, "restitution", "", &why));
  EXPECT_FALSE(Evaluate(o, "c.speed_before", "", &why));
  EXPECT_NE(why.find("'c'"), std::string::npos) << why;
  EXPECT_FALSE(Evaluate(o, "a.speed_sideways", "", &why));
}

// key.json holds a key value as every estimate (core::EstimateJson): value,
// sigma and interval_95 in the question's unit, the heading in degrees the
// same way; it reads back to the SI value within rounding (1e-12 relative).
TEST(HomeworkKey, KeyValueJsonIsAnEstimateInTheQuestionsUnitAndReadsBack) {
  KeyValue k;
  k.dimension = Dimension::kSpeed;
  k.unit = "cm/s";
  k.value_si = 0.4321;
  k.sigma_si = 0.012;
  k.heading_rad = 0.7;
  k.heading_sigma_rad = 0.03;
  k.slips.push_back({"one-body", "one body only", 0.25});
  const Json j = KeyValueJson(k);
  EXPECT_EQ(j.at("unit"), "cm/s");
  EXPECT_NEAR(j.at("value").get<double>(), 43.21, 1e-9);
  EXPECT_NEAR(j.at("sigma").get<double>(), 1.2, 1e-9);
  EXPECT_NEAR(j.at("interval_95")[1].get<double>(), 43.21 + 1.959963984540054 * 1.2, 1e-9);
  EXPECT_NEAR(j.at("heading_deg").at("value").get<double>(), 0.7 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(j.at("slips")[0].at("value").get<double>(), 25.0, 1e-9);
  EXPECT_FALSE(j.contains("value_si"));
  const KeyValue back = KeyValueFromJson(Json::parse(j.dump()), "key.json", "key.q");
  EXPECT_NEAR(back.value_si, k.value_si, 1e-12 * k.value_si);
  ASSERT_TRUE(back.sigma_si && back.heading_rad && back.heading_sigma_rad);
  EXPECT_NEAR(*back.sigma_si, 0.012, 1e-14);
  EXPECT_NEAR(*back.heading_rad, 0.7, 1e-14);
  EXPECT_NEAR(*back.heading_sigma_rad, 0.03, 1e-14);
  EXPECT_NEAR(back.slips.at(0).value_si, 0.25, 1e-14);
  // Without a sigma: null, and none read back.
  k.sigma_si.reset();
  EXPECT_TRUE(KeyValueJson(k).at("sigma").is_null());
  EXPECT_FALSE(KeyValueFromJson(KeyValueJson(k), "key.json", "key.q").sigma_si);
  EXPECT_THROW(KeyValueFromJson(Json{{"unit", "m/s"}}, "key.json", "key.q"), core::InputError);
}

}  // namespace
}  // namespace crashlab::homework

// core/estimate.h: the one JSON shape and the one text of an estimate.
#include "core/estimate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"

namespace crashlab::core {
namespace {

TEST(Estimate, JsonHasValueSigmaAndInterval) {
  const Estimate e = MakeEstimate(0.4323, 0.0013, 1.96);
  const nlohmann::ordered_json j = EstimateJson(e);
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j.begin().key(), "value");
  EXPECT_EQ(j["value"].get<double>(), 0.4323);
  EXPECT_EQ(j["sigma"].get<double>(), 0.0013);
  EXPECT_NEAR(j["interval_95"][0].get<double>(), 0.429752, 1e-12);
  EXPECT_NEAR(j["interval_95"][1].get<double>(), 0.434848, 1e-12);
  const nlohmann::ordered_json none = EstimateJson(MakeEstimate(2.0, std::nullopt, 1.96));
  EXPECT_EQ(none.dump(), R"({"value":2.0,"sigma":null,"interval_95":null})");
  EXPECT_TRUE(EstimateJson(MakeEstimate(NAN, 0.1, 1.96))["value"].is_null());
}

TEST(Estimate, JsonScalesEveryField) {
  const nlohmann::ordered_json j = EstimateJson(MakeEstimate(M_PI / 2, 0.01, 2.0), kDegPerRad);
  EXPECT_NEAR(j["value"].get<double>(), 90.0, 1e-12);
  EXPECT_NEAR(j["sigma"].get<double>(), 0.01 * kDegPerRad, 1e-12);
  EXPECT_NEAR(j["interval_95"][1].get<double>(), 90.0 + 0.02 * kDegPerRad, 1e-12);
}

// The sigma to two significant figures, the value to the same place.
TEST(Estimate, TextRoundsToWhatTheSigmaSupports) {
  EXPECT_EQ(FormatEstimate(MakeEstimate(0.43231, 0.01312, 1.96)), "0.432 \xC2\xB1 0.013");
  EXPECT_EQ(FormatEstimate(MakeEstimate(1234.5, 56.0, 1.96)), "1234 \xC2\xB1 56");
  EXPECT_EQ(FormatEstimate(MakeEstimate(-0.085, 0.170, 1.96)), "-0.09 \xC2\xB1 0.17");
  EXPECT_EQ(FormatEstimate(MakeEstimate(0.4323, std::nullopt, 1.96)), "0.4323 (\xCF\x83 n/a)");
  EXPECT_EQ(FormatEstimate(MakeEstimate(NAN, 0.1, 1.96)), "n/a");
  EXPECT_EQ(FormatEstimate(MakeEstimate(0.42, 0.0013, 1.96), 1.0, 4, true), "0.4200 +- 0.0013");
  EXPECT_EQ(FormatEstimate(MakeEstimate(M_PI, 0.001, 1.96), kDegPerRad, 1), "180.0 \xC2\xB1 0.1");
  // A sigma that rounds up to a power of ten keeps two figures: 0.10, not 0.100.
  EXPECT_EQ(FormatEstimate(MakeEstimate(0.5732, 0.0995, 1.96)), "0.57 \xC2\xB1 0.10");
  EXPECT_EQ(SigmaDecimals(0.0237), 3);
  EXPECT_EQ(SigmaDecimals(0.0995), 2);
  EXPECT_EQ(SigmaDecimals(36.0), 0);
  // Unclamped, as the summary rounds: 236 -> tens, 99.7 -> hundreds (100).
  EXPECT_EQ(SigmaPlaces(0.0237), 3);
  EXPECT_EQ(SigmaPlaces(236.0), -1);
  EXPECT_EQ(SigmaPlaces(99.7), -1);
  EXPECT_EQ(SigmaDecimals(99.7), 0);
}

// Numbers without a sigma, as a person reads them: no exponent, digits grouped.
TEST(Estimate, GroupedNumbersHaveNoExponent) {
  EXPECT_EQ(FormatGrouped(1.69431e6), "1,690,000");
  EXPECT_EQ(FormatGrouped(-322836), "-323,000");
  EXPECT_EQ(FormatGrouped(999.4), "999");
  EXPECT_EQ(FormatGrouped(13.4182), "13.4");
  EXPECT_EQ(FormatGrouped(5.9e7, 2), "59,000,000");
  EXPECT_EQ(FormatGrouped(std::nan("")), "n/a");
}

}  // namespace
}  // namespace crashlab::core

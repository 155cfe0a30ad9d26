#include "core/random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace crashlab::core {
namespace {

TEST(Rng, SameSeedSameStreamSameNumbers) {
  Rng a(7, RandomStream::kSensorNoise, 3), b(7, RandomStream::kSensorNoise, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(Rng, StreamsAndIndicesAreIndependent) {
  Rng a(7, RandomStream::kSensorNoise, 0), b(7, RandomStream::kRenderNoise, 0),
      c(7, RandomStream::kSensorNoise, 1);
  int same_ab = 0, same_ac = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.NextU64();
    same_ab += x == b.NextU64();
    same_ac += x == c.NextU64();
  }
  EXPECT_EQ(same_ab, 0);
  EXPECT_EQ(same_ac, 0);
}

TEST(Rng, NormalHasUnitMomentsWithinSamplingError) {
  Rng rng(1, RandomStream::kMonteCarlo);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // 5 standard errors: sd(mean) = 1/sqrt(n) = 0.0022, sd(var) = sqrt(2/n) = 0.0032.
  EXPECT_NEAR(mean, 0.0, 0.011);
  EXPECT_NEAR(var, 1.0, 0.016);
}

}  // namespace
}  // namespace crashlab::core

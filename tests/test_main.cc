// Shared test main. crashlab has no global random generator to reseed: every
// random stream is derived from an explicit seed (core/random.h), so each test
// is deterministic by construction.
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

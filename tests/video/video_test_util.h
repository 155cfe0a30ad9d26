// Shared helpers for the video tests: where the real footage lives.
#pragma once

#include <filesystem>
#include <string>

namespace crashlab::video::testing {

// Tests run from the project root; the real footage is beside the project.
inline const std::filesystem::path kRealDir = "../shared/datasets/real";
inline const std::filesystem::path kPucksDir = kRealDir / "pucks_collide";
inline const std::filesystem::path kPucksTrk = kPucksDir / "PucksCollide.trk";
inline const std::filesystem::path kPucksVideo = kPucksDir / "videos" / "PucksCollide.mp4";
inline const std::filesystem::path kCartsTrk = kRealDir / "two_carts" / "two-carts_two-carts.trk";

}  // namespace crashlab::video::testing

// Skips the current test when the real-footage folder is absent (a user's
// clone has no ../shared).
#define CRASHLAB_REQUIRE_REAL_FOOTAGE()                                               \
  do {                                                                                \
    if (!std::filesystem::exists(::crashlab::video::testing::kPucksTrk)) {            \
      GTEST_SKIP() << "real footage not found at "                                    \
                   << std::filesystem::absolute(::crashlab::video::testing::kRealDir) \
                   << " (it lives in ../shared/datasets/real beside the project)";    \
    }                                                                                 \
  } while (false)

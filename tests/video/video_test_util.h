// Shared helpers for the video tests: where the real footage lives.
#pragma once

#include <filesystem>
#include <string>

namespace crashlab::video::testing {

// Tests run from the project root; the real footage is bundled in datasets/real.
inline const std::filesystem::path kRealDir = "datasets/real";
inline const std::filesystem::path kPucksDir = kRealDir / "pucks_collide";
inline const std::filesystem::path kPucksTrk = kPucksDir / "PucksCollide.trk";
inline const std::filesystem::path kPucksVideo = kPucksDir / "videos" / "PucksCollide.mp4";
inline const std::filesystem::path kCartsTrk = kRealDir / "two_carts" / "two-carts_two-carts.trk";

}  // namespace crashlab::video::testing

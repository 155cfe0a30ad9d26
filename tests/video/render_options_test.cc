// RenderOptions::Check: the exposure may be the whole frame interval, however
// the milliseconds of `crashlab render --exposure-ms` round to seconds.
#include <gtest/gtest.h>

#include "core/error.h"
#include "video/render.h"

namespace crashlab::video {
namespace {

TEST(RenderOptions, DefaultExposureFitsUpTo120Fps) {
  for (double fps : {25.0, 30.0, 60.0, 120.0}) {
    RenderOptions o;
    o.fps = fps;
    o.exposure_s = 1e-3 * (1000.0 / 120.0);  // the CLI's default, 8.333 ms
    EXPECT_NO_THROW(o.Check()) << fps << " fps";
  }
}

TEST(RenderOptions, RejectsAnExposureLongerThanAFrame) {
  RenderOptions o;
  o.fps = 240.0;
  o.exposure_s = 1.0 / 120.0;
  EXPECT_THROW(o.Check(), core::InputError);
  o.exposure_s = -0.001;
  EXPECT_THROW(o.Check(), core::InputError);
}

}  // namespace
}  // namespace crashlab::video

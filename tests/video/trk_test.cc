#include "video/trk.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "tests/video/video_test_util.h"

namespace crashlab::video {
namespace {

using testing::kCartsTrk;
using testing::kPucksTrk;

// A minimal Tracker project; `extra` goes inside the root.
std::string MiniTrk(const std::string& xscale = "100.0", const std::string& extra = "") {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<object class="org.opensourcephysics.cabrillo.tracker.TrackerPanel">
  <property name="videoclip" type="object">
  <object class="org.opensourcephysics.media.core.VideoClip">
    <property name="startframe" type="int">2</property>
  </object>
  </property>
  <property name="clipcontrol" type="object">
  <object class="org.opensourcephysics.media.core.StepperClipControl">
    <property name="delta_t" type="double">40.0</property>
  </object>
  </property>
  <property name="coords" type="object">
  <object class="org.opensourcephysics.media.core.ImageCoordSystem">
    <property name="framedata" type="array">
      <property name="[0]" type="object">
      <object class="org.opensourcephysics.media.core.ImageCoordSystem$FrameData">
        <property name="xorigin" type="double">10.0</property>
        <property name="yorigin" type="double">200.0</property>
        <property name="angle" type="double">90.0</property>
        <property name="xscale" type="double">)" +
         xscale + R"(</property>
        <property name="yscale" type="double">100.0</property>
      </object>
      </property>
    </property>
  </object>
  </property>
)" + extra +
         R"(
  <property name="tracks" type="collection">
    <property name="item" type="object">
    <object class="org.opensourcephysics.cabrillo.tracker.PointMass">
      <property name="mass" type="double">2.5</property>
      <property name="name" type="string">a &amp; b</property>
      <property name="framedata" type="array">
        <property name="[4]" type="object">
        <object class="org.opensourcephysics.cabrillo.tracker.PointMass$FrameData">
          <property name="x" type="double">110.0</property>
          <property name="y" type="double">200.0</property>
        </object>
        </property>
      </property>
    </object>
    </property>
  </property>
</object>
)";
}

TEST(TrkOptionsTest, DefaultsPass) { EXPECT_NO_THROW(TrkOptions{}.Check()); }

TEST(TrkOptionsTest, RejectsUnknownUnit) {
  TrkOptions o;
  o.length_unit = "furlong";
  EXPECT_THROW(o.Check(), core::InputError);
}

TEST(TrkTest, MinimalProjectAndAngleSign) {
  TrkOptions o;
  o.length_unit = "m";
  o.mass_unit = "kg";
  const TrkProject p = ParseTrk(MiniTrk(), "mini.trk", o);
  EXPECT_EQ(p.start_frame, 2);
  EXPECT_EQ(p.step_size, 1);
  EXPECT_DOUBLE_EQ(p.delta_t_s, 0.040);
  ASSERT_EQ(p.tracks.size(), 1u);
  EXPECT_EQ(p.tracks[0].name, "a & b");
  ASSERT_EQ(p.tracks[0].points.size(), 1u);
  EXPECT_EQ(p.tracks[0].points[0].frame, 4);
  EXPECT_DOUBLE_EQ(*p.tracks[0].mass_kg, 2.5);
  // World x axis turned 90 degrees counter-clockwise on screen points up the
  // screen (-v); a point 100 px to the right of the origin lies on world -y.
  const Point2 right = p.FloorFromImage(0, {110.0, 200.0});
  EXPECT_NEAR(right.x, 0.0, 1e-12);
  EXPECT_NEAR(right.y, -1.0, 1e-12);
  const Point2 up = p.FloorFromImage(0, {10.0, 100.0});
  EXPECT_NEAR(up.x, 1.0, 1e-12);
  EXPECT_NEAR(up.y, 0.0, 1e-12);
}

TEST(TrkTest, MissingLengthUnitIsAnErrorNotAGuess) {
  try {
    ParseTrk(MiniTrk(), "mini.trk");
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "length_unit");
    EXPECT_NE(std::string(e.what()).find("--trk-unit"), std::string::npos) << e.what();
  }
}

TEST(TrkTest, ConflictingUnitIsAnError) {
  TrkOptions o;
  o.length_unit = "cm";
  const std::string extra = R"(<property name="length_unit" type="string">m</property>)";
  EXPECT_THROW(ParseTrk(MiniTrk("100.0", extra), "mini.trk", o), core::InputError);
  o.length_unit = "m";
  EXPECT_EQ(ParseTrk(MiniTrk("100.0", extra), "mini.trk", o).length_unit, "m");
}

TEST(TrkTest, BadNumberNamesFieldAndLine) {
  TrkOptions o;
  o.length_unit = "m";
  try {
    ParseTrk(MiniTrk("lots"), "mini.trk", o);
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "mini.trk");
    EXPECT_EQ(e.field(), "coords.framedata[0].xscale");
    EXPECT_EQ(e.line(), 21);
  }
  EXPECT_THROW(ParseTrk(MiniTrk("-3"), "mini.trk", o), core::InputError);
}

TEST(TrkTest, MalformedXmlIsAnInputError) {
  TrkOptions o;
  o.length_unit = "m";
  const std::string text = MiniTrk();
  for (std::size_t cut : {std::size_t{0}, std::size_t{40}, text.size() / 2, text.size() - 3}) {
    EXPECT_THROW(ParseTrk(text.substr(0, cut), "cut.trk", o), core::InputError) << cut;
  }
  EXPECT_THROW(ParseTrk("<object class=\"Other\"/>", "x.trk", o), core::InputError);
  EXPECT_THROW(ParseTrk("<a><b></a></b>", "x.trk", o), core::InputError);
  EXPECT_THROW(LoadTrk("/nonexistent/file.trk", o), core::InputError);
}

TEST(TrkRealTest, PucksProjectSettings) {
  CRASHLAB_REQUIRE_REAL_FOOTAGE();
  TrkOptions o;
  o.length_unit = "cm";
  const TrkProject p = LoadTrk(kPucksTrk.string(), o);
  EXPECT_EQ(p.video_path, "videos/PucksCollide.mp4");
  EXPECT_EQ(p.start_frame, 3);
  EXPECT_EQ(p.step_size, 4);
  EXPECT_EQ(p.step_count, 8);
  EXPECT_NEAR(p.delta_t_s, 0.0333667, 1e-7);
  EXPECT_DOUBLE_EQ(p.metres_per_unit, 0.01);
  ASSERT_EQ(p.coords.size(), 1u);
  EXPECT_NEAR(p.coords[0].angle_rad * 180.0 / M_PI, 39.534, 1e-3);
  ASSERT_EQ(p.tracks.size(), 2u);
  EXPECT_EQ(p.tracks[0].name, "blue puck");
  EXPECT_EQ(p.tracks[1].name, "red puck");
  for (const auto& t : p.tracks) {
    EXPECT_EQ(t.points.size(), 8u);
    EXPECT_EQ(t.points.front().frame, 3);
    EXPECT_EQ(t.points.back().frame, 31);
    EXPECT_DOUBLE_EQ(*t.mass, 50.0);
    EXPECT_FALSE(t.mass_kg.has_value());  // the file names no mass unit
  }
  o.mass_unit = "g";
  EXPECT_DOUBLE_EQ(*LoadTrk(kPucksTrk.string(), o).tracks[0].mass_kg, 0.05);
  // No unit given: an error, never a guess.
  EXPECT_THROW(LoadTrk(kPucksTrk.string()), core::InputError);
}

// The project's author put the origin on the pucks' centre of mass at the
// first marked frame and turned the x axis along its motion. Equal masses on
// an air table: the centre of mass moves in a straight line at constant speed.
// In floor coordinates it must therefore stay on y = 0 and advance uniformly;
// a wrong sign of the angle or of the y axis would send it off at 80 degrees.
TEST(TrkRealTest, PucksCentreOfMassRunsAlongWorldX) {
  CRASHLAB_REQUIRE_REAL_FOOTAGE();
  TrkOptions o;
  o.length_unit = "cm";
  const TrkProject p = LoadTrk(kPucksTrk.string(), o);
  const auto& blue = p.FindTrack("blue puck")->points;
  const auto& red = p.FindTrack("red puck")->points;
  ASSERT_EQ(blue.size(), red.size());
  std::vector<double> xs;
  for (std::size_t i = 0; i < blue.size(); ++i) {
    ASSERT_EQ(blue[i].frame, red[i].frame);
    const Point2 b = p.FloorFromImage(blue[i].frame, {blue[i].x_px, blue[i].y_px});
    const Point2 r = p.FloorFromImage(red[i].frame, {red[i].x_px, red[i].y_px});
    const Point2 cm{(b.x + r.x) / 2, (b.y + r.y) / 2};
    EXPECT_NEAR(cm.y, 0.0, 0.004) << "frame " << blue[i].frame;  // hand marks: ~1 px = 2.7 mm
    xs.push_back(cm.x);
  }
  EXPECT_NEAR(xs.front(), 0.0, 0.002);
  const double step = (xs.back() - xs.front()) / static_cast<double>(xs.size() - 1);
  EXPECT_GT(step, 0.0);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    EXPECT_NEAR(xs[i], xs.front() + step * static_cast<double>(i), 0.004) << i;
  }
  // The scale bar at the left (10 cm segments): the calibration tape from
  // (19.6, 219.9) to (20.3, 36.0) px spans five segments, 0.5 m.
  const Point2 a = p.FloorFromImage(3, {19.59654178674351, 219.94236311239194});
  const Point2 b = p.FloorFromImage(3, {20.28818443804034, 35.96541786743516});
  EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), 0.50, 0.001);
}

TEST(TrkRealTest, RoundTripImageFloorImage) {
  CRASHLAB_REQUIRE_REAL_FOOTAGE();
  TrkOptions o;
  o.length_unit = "cm";
  const TrkProject p = LoadTrk(kPucksTrk.string(), o);
  for (const Point2 px :
       {Point2{0, 0}, Point2{320, 240}, Point2{131.46, 170.9}, Point2{57.3, 12.25}}) {
    const Point2 back = p.ImageFromFloor(7, p.FloorFromImage(7, px));
    EXPECT_NEAR(back.x, px.x, 1e-9);
    EXPECT_NEAR(back.y, px.y, 1e-9);
  }
}

TEST(TrkRealTest, TwoCartsNamesItsUnits) {
  CRASHLAB_REQUIRE_REAL_FOOTAGE();
  const TrkProject p = LoadTrk(kCartsTrk.string());
  EXPECT_EQ(p.length_unit, "m");
  EXPECT_EQ(p.mass_unit, "kg");
  EXPECT_DOUBLE_EQ(p.delta_t_s, 0.2);
  const TrkTrack* cart2 = p.FindTrack("cart 2");
  ASSERT_NE(cart2, nullptr);
  EXPECT_DOUBLE_EQ(*cart2->mass_kg, 1.0);
  // Cart 2 rolls along the origin's row (y = 0) at constant speed, to the right (+x).
  const Point2 first =
      p.FloorFromImage(0, {cart2->points.front().x_px, cart2->points.front().y_px});
  const Point2 last = p.FloorFromImage(14, {cart2->points.back().x_px, cart2->points.back().y_px});
  EXPECT_NEAR(first.y, 0.0, 0.005);
  EXPECT_NEAR(last.y, 0.0, 0.005);
  EXPECT_GT(last.x - first.x, 0.3);
  TrkOptions conflicting;
  conflicting.length_unit = "cm";
  EXPECT_THROW(LoadTrk(kCartsTrk.string(), conflicting), core::InputError);
}

}  // namespace
}  // namespace crashlab::video

namespace crashlab::video {
namespace {

// Cut the real project anywhere: every prefix is either an InputError or (the
// whole file) a project; never a crash or a silently partial project.
TEST(TrkRealTest, EveryPrefixFailsCleanly) {
  CRASHLAB_REQUIRE_REAL_FOOTAGE();
  std::ifstream in(testing::kPucksTrk, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 1000u);
  TrkOptions o;
  o.length_unit = "cm";
  const std::size_t end = text.find_last_not_of(" \r\n") + 1;  // the closing tag's last byte
  int errors = 0;
  for (std::size_t cut = 0; cut < end; cut += 37) {
    try {
      ParseTrk(text.substr(0, cut), "cut.trk", o);
      ADD_FAILURE() << "a prefix of " << cut << " bytes parsed";
    } catch (const core::InputError& e) {
      ++errors;
      EXPECT_EQ(e.file(), "cut.trk");
    }
  }
  EXPECT_GT(errors, 700);
  EXPECT_EQ(ParseTrk(text, "whole.trk", o).tracks.size(), 2u);
}

}  // namespace
}  // namespace crashlab::video

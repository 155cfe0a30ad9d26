#include "video/trk.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>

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

// Tracker projects come from other people's machines: hostile or broken files
// are an InputError naming the file, never a crash, a hang or a huge
// allocation.
std::filesystem::path TempFile(const std::string& name, const std::string& bytes) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(TrkHostileTest, FileOverTheSizeCapIsRefusedUnread) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "huge.trk";
  std::ofstream(path, std::ios::binary) << MiniTrk();
  std::filesystem::resize_file(path, kMaxTrkBytes + 1);  // sparse: no 64 MiB written
  try {
    LoadTrk(path.string(), TrkOptions{"m", ""});
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.message().find("too large"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
  EXPECT_NE(ErrorOf([] {
              ParseTrk(std::string(kMaxTrkBytes + 1, ' '), "big.trk", {"m", ""});
            }).find("too large"),
            std::string::npos);
  // At the cap is not too large (white space padding a real project).
  std::string padded = MiniTrk();
  padded.resize(kMaxTrkBytes, ' ');
  EXPECT_EQ(ParseTrk(padded, "padded.trk", {"m", ""}).tracks.size(), 1u);
}

TEST(TrkHostileTest, BillionLaughsIsRejectedUnexpanded) {
  std::string dtd = "<!DOCTYPE object [\n  <!ENTITY lol \"lol\">\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string prev = i == 1 ? "lol" : "lol" + std::to_string(i - 1);
    dtd += "  <!ENTITY lol" + std::to_string(i) + " \"";
    for (int k = 0; k < 10; ++k) dtd += "&" + prev + ";";
    dtd += "\">\n";
  }
  dtd += "]>\n";
  std::string text = MiniTrk();
  text.insert(text.find("<object"), dtd);  // after the XML declaration
  // Declared but unused: the DTD is skipped, the project reads as before.
  EXPECT_EQ(ParseTrk(text, "laughs.trk", {"m", ""}).tracks.at(0).name, "a & b");
  // Used: never expanded (10^9 "lol"s), rejected where it is used.
  const std::size_t name_at = text.find("a &amp; b");
  ASSERT_NE(name_at, std::string::npos);
  text.replace(name_at, 9, "&lol9;");
  try {
    ParseTrk(text, "laughs.trk", {"m", ""});
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "laughs.trk");
    EXPECT_EQ(e.line(), 1 + std::count(text.begin(), text.begin() + name_at, '\n'));
    EXPECT_NE(e.message().find("unknown entity &lol9;"), std::string::npos) << e.what();
  }
  // An external entity (a file on the reader's machine) is never read either.
  std::string external = MiniTrk();
  external.insert(external.find("<object"),
                  "<!DOCTYPE object [<!ENTITY x SYSTEM \"file:///etc/passwd\">]>\n");
  external.replace(external.find("a &amp; b"), 9, "&x;");
  EXPECT_NE(ErrorOf([&] {
              ParseTrk(external, "xxe.trk", {"m", ""});
            }).find("unknown entity &x;"),
            std::string::npos);
}

TEST(TrkHostileTest, BinaryGarbageIsMalformed) {
  std::mt19937 rng(20240611);
  for (int trial = 0; trial < 50; ++trial) {
    std::string bytes(1 + rng() % 4096, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xFF);
    if (trial % 2 == 1) bytes.insert(0, MiniTrk().substr(0, rng() % MiniTrk().size()));
    const auto path = TempFile("garbage.trk", bytes);
    try {
      LoadTrk(path.string(), TrkOptions{"m", ""});
      ADD_FAILURE() << "garbage parsed, trial " << trial;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.file(), path.string());
    }
  }
  // A NUL byte anywhere, even after a whole project, is binary data.
  const std::string with_nul = MiniTrk() + std::string(1, '\0');
  EXPECT_NE(ErrorOf([&] {
              ParseTrk(with_nul, "nul.trk", {"m", ""});
            }).find("NUL"),
            std::string::npos);
}

TEST(TrkHostileTest, EmptyFileIsMalformed) {
  const auto path = TempFile("empty.trk", "");
  try {
    LoadTrk(path.string(), TrkOptions{"m", ""});
    FAIL() << "expected InputError";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(e.message().find("malformed XML: expected the root element"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ParseTrk("  \n", "blank.trk", {"m", ""}), core::InputError);
  EXPECT_THROW(ParseTrk("<?xml version=\"1.0\"?>\n", "prolog.trk", {"m", ""}), core::InputError);
}

// What the XML reader refuses, each with the line it is on.
TEST(TrkHostileTest, StrictXmlNamesTheLine) {
  auto line_of = [](const std::string& text) {
    try {
      ParseTrk(text, "x.trk", {"m", ""});
    } catch (const core::InputError& e) {
      return e.line();
    }
    return -1;
  };
  const std::string mini = MiniTrk();
  const int last = static_cast<int>(std::count(mini.begin(), mini.end(), '\n'));
  EXPECT_EQ(line_of(mini + "junk"), last + 1);       // after the root
  EXPECT_EQ(line_of(mini + "<object/>"), last + 1);  // a second root
  EXPECT_EQ(line_of("junk\n" + mini), 1);            // before the root
  EXPECT_EQ(line_of("<a b=\"1\" b=\"2\"/>"), 1);     // duplicate attribute
  EXPECT_EQ(line_of("\n<a b=\"x<y\"/>"), 2);         // '<' in a value
  EXPECT_EQ(line_of("<a>\n\n&bogus;</a>"), 3);       // unknown entity
  EXPECT_EQ(line_of("<a>&#x110000;</a>"), 1);        // out of range
  EXPECT_EQ(line_of("<a>\n&#xZZ;</a>"), 2);          // bad reference
  EXPECT_EQ(line_of(std::string(300, '<')), 1);      // not XML
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "<a>\n";
  for (int i = 0; i < 300; ++i) deep += "</a>";
  EXPECT_EQ(line_of(deep), 257);  // elements nested too deeply
}

TEST(TrkRealTest, PucksProjectSettings) {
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

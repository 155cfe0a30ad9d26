// Tracker tests: synthetic footage with exact ground truth, then the real
// air-table clip against Tracker's hand marks.
#include "video/tracker.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "tests/video/csrt_baseline.h"
#include "tests/video/video_test_util.h"
#include "video/trk.h"

namespace crashlab::video {
namespace {

using testing::kPucksTrk;
using testing::kPucksVideo;

std::filesystem::path FreshDir(const std::string& stem) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir =
      std::filesystem::temp_directory_path() / ("crashlab_video_" + std::string(info->name()) +
                                                "_" + stem + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<VehicleToTrack> Pucks() {
  return {{"blue", ParseMarkerColor("blue")}, {"red", ParseMarkerColor("red")}};
}

// ------------------------------------------------------------ options, colours

TEST(TrackerOptionsTest, DefaultsPass) { EXPECT_NO_THROW(TrackerOptions{}.Check()); }

TEST(TrackerOptionsTest, RejectsOutOfRange) {
  TrackerOptions o;
  o.count = 0;
  EXPECT_THROW(o.Check(), core::InputError);
  o = TrackerOptions{};
  o.gate_px = -1;
  EXPECT_THROW(o.Check(), core::InputError);
  o = TrackerOptions{};
  o.max_area_ratio = 0.5;
  EXPECT_THROW(o.Check(), core::InputError);
}

TEST(MarkerColorTest, NamesAndRanges) {
  EXPECT_DOUBLE_EQ(*ParseMarkerColor("red")->hue_center_deg, 0.0);
  EXPECT_DOUBLE_EQ(*ParseMarkerColor("blue")->hue_center_deg, 225.0);
  const auto r = ParseMarkerColor("hsv(340-20, 0.3-1, 0.2-0.9)");
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->hue_center_deg.has_value());
  EXPECT_DOUBLE_EQ(r->hue_min_deg, 340);
  EXPECT_DOUBLE_EQ(r->hue_max_deg, 20);
  EXPECT_DOUBLE_EQ(r->value_max, 0.9);
  for (const char* bad : {"", "Red", "teal", "hsv(1-2,3)", "hsv(0-400, 0-1, 0-1)",
                          "hsv(0-10, 0.5-0.2, 0-1)", "hsv(a-b, 0-1, 0-1)", "hsv(0-10, 0-1, 0-1"}) {
    EXPECT_FALSE(ParseMarkerColor(bad).has_value()) << bad;
  }
}

// ------------------------------------------------------------ synthetic footage

struct SyntheticClip {
  std::filesystem::path path;
  // Ground truth per frame: centre of each disc [px].
  std::vector<std::array<cv::Point2d, 2>> truth;
};

// Two discs (blue, red) with a white three-spoke pattern and a white rim, as
// on the real pucks, slide towards each other on a dark table, touch and
// bounce back (equal masses, elastic, head-on: they swap velocities). Drawn
// 4x oversampled and shrunk, so the edges are anti-aliased and the true
// centres sub-pixel. MJPG in AVI: lossy like real footage.
SyntheticClip MakeCollisionClip(const std::filesystem::path& dir, int frames = 30) {
  SyntheticClip clip;
  clip.path = dir / "collision.avi";
  const cv::Size size(320, 240);
  const int ss = 4;
  cv::VideoWriter w(clip.path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, size);
  EXPECT_TRUE(w.isOpened());
  const double radius = 17.0;
  // Blue from the left at 6 px/frame, red from the right at -4 px/frame, a
  // small vertical offset so the contact is oblique enough to test the split.
  cv::Point2d blue(60.3, 118.6), red(262.7, 126.2);
  cv::Point2d vb(6.0, 0.2), vr(-4.0, -0.1);
  for (int f = 0; f < frames; ++f) {
    clip.truth.push_back({blue, red});
    cv::Mat big(size * ss, CV_8UC3, cv::Scalar(8, 12, 10));
    auto disc = [&](cv::Point2d c, cv::Scalar colour) {
      const cv::Point cc(cvRound(c.x * ss + (ss - 1) / 2.0), cvRound(c.y * ss + (ss - 1) / 2.0));
      cv::circle(big, cc, cvRound(radius * ss), cv::Scalar(220, 225, 225), cv::FILLED, cv::LINE_AA);
      cv::circle(big, cc, cvRound((radius - 2.5) * ss), colour, cv::FILLED, cv::LINE_AA);
      for (int k = 0; k < 3; ++k) {
        const double a = k * 2.0 * M_PI / 3.0 + 0.4;
        cv::line(
            big, cc,
            cc + cv::Point(cvRound(std::cos(a) * radius * ss), cvRound(std::sin(a) * radius * ss)),
            cv::Scalar(220, 225, 225), 2 * ss, cv::LINE_AA);
      }
    };
    disc(blue, cv::Scalar(150, 110, 60));  // BGR: a washed-out blue
    disc(red, cv::Scalar(40, 50, 150));    // a brownish red
    cv::Mat frame;
    // INTER_AREA averages each 4x4 block: the block's centre maps to the
    // small pixel's centre, consistent with the centre offset above.
    cv::resize(big, frame, size, 0, 0, cv::INTER_AREA);
    w.write(frame);
    // Elastic contact of equal masses: exchange the velocity components
    // along the line of centres, once the rims overlap by a pixel or two (a
    // real contact shows as one merged silhouette for a frame or more).
    const cv::Point2d next_b = blue + vb, next_r = red + vr;
    const cv::Point2d d = next_r - next_b;
    if (cv::norm(d) < 2 * radius - 2.0 && (vr - vb).dot(d) < 0) {
      const cv::Point2d n = d / cv::norm(d);
      const double ub = vb.dot(n), ur = vr.dot(n);
      vb += (ur - ub) * n;
      vr += (ub - ur) * n;
    }
    blue += vb;
    red += vr;
  }
  return clip;
}

struct Errors {
  double rmse_px[2] = {0, 0};
  int swaps = 0;
  int missing = 0;
};

Errors Compare(const TrackResult& r, const std::vector<std::array<cv::Point2d, 2>>& truth) {
  Errors e;
  int n[2] = {0, 0};
  double se[2] = {0, 0};
  for (const Detection& p : r.points) {
    if (p.frame >= static_cast<int>(truth.size())) continue;
    if (!p.found()) {
      ++e.missing;
      continue;
    }
    const cv::Point2d got(p.u_px, p.v_px);
    const cv::Point2d own = truth[p.frame][p.vehicle];
    const cv::Point2d other = truth[p.frame][1 - p.vehicle];
    if (cv::norm(got - other) < cv::norm(got - own)) ++e.swaps;
    se[p.vehicle] += (got - own).dot(got - own);
    ++n[p.vehicle];
    if (std::getenv("CRASHLAB_TEST_VERBOSE")) {
      std::printf("  frame %2d vehicle %d error (%+.2f, %+.2f) px %s\n", p.frame, p.vehicle,
                  got.x - own.x, got.y - own.y, TrackQualityName(p.quality));
    }
  }
  for (int v = 0; v < 2; ++v) e.rmse_px[v] = n[v] ? std::sqrt(se[v] / n[v]) : INFINITY;
  return e;
}

TEST(TrackerSyntheticTest, ColorModeKeepsIdentitiesThroughContact) {
  const auto dir = FreshDir("synth");
  const SyntheticClip clip = MakeCollisionClip(dir);
  TrackerOptions o;
  const TrackResult r = TrackVideo(clip.path.string(), Pucks(), o);
  ASSERT_EQ(r.summary.frames_read, 30);
  EXPECT_FALSE(r.summary.truncated);
  const Errors e = Compare(r, clip.truth);
  std::printf("[ synthetic color ] RMSE blue %.3f px, red %.3f px; merged frames %d/%d; swaps %d\n",
              e.rmse_px[0], e.rmse_px[1], r.summary.merged_frames[0], r.summary.merged_frames[1],
              e.swaps);
  EXPECT_EQ(e.swaps, 0);
  EXPECT_EQ(e.missing, 0);
  EXPECT_GT(r.summary.merged_frames[0], 0) << "the clip should make the discs touch";
  EXPECT_LT(e.rmse_px[0], 0.5);
  EXPECT_LT(e.rmse_px[1], 0.5);
  // Container time: MJPG at 25 fps has exact timestamps 0.04 s apart.
  for (const Detection& p : r.points) EXPECT_NEAR(p.t_s, 0.04 * p.frame, 1e-9);
  std::filesystem::remove_all(dir);
}

// Two large ArUco tags (150 px black squares, as in a close-up phone view)
// gliding and turning on grey card, drawn 4x oversampled: the pattern
// alignment and the frame-to-frame following work at any tag size (the
// alignment window grows with the tag), to a small fraction of a pixel.
TEST(TrackerSyntheticTest, ArucoModeLargeTagsToAFractionOfAPixel) {
  const auto dir = FreshDir("synth_aruco");
  const auto path = dir / "tags.avi";
  const cv::Size size(640, 480);
  const int ss = 4, frames = 20;
  cv::VideoWriter w(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, size);
  ASSERT_TRUE(w.isOpened());
  const auto dictionary = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  std::vector<std::array<cv::Point2d, 2>> truth;
  for (int f = 0; f < frames; ++f) {
    const cv::Point2d c[2] = {{150.3 + 3.1 * f, 240.2 + 0.7 * f}, {480.6 - 2.3 * f, 235.4}};
    const double angle[2] = {0.02 * f, 0.5 - 0.01 * f};
    truth.push_back({c[0], c[1]});
    cv::Mat big(size * ss, CV_8UC3, cv::Scalar(120, 125, 130));
    for (int k = 0; k < 2; ++k) {
      cv::Mat tag;
      cv::aruco::drawMarker(dictionary, k + 4, 600, tag, 1);
      cv::Mat paper(800, 800, CV_8U, cv::Scalar(235));
      tag.copyTo(paper(cv::Rect(100, 100, 600, 600)));
      // The black square (paper pixels 100-699) to 150 px about c[k]; pixel
      // centres at integers on both, small pixel c <-> big (c + 0.5) ss - 0.5.
      const double h = 75.0;
      cv::Point2f from[4] = {{99.5f, 99.5f}, {699.5f, 99.5f}, {699.5f, 699.5f}, {99.5f, 699.5f}};
      const cv::Point2d local[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
      cv::Point2f to[4];
      for (int i = 0; i < 4; ++i) {
        const double x = std::cos(angle[k]) * local[i].x - std::sin(angle[k]) * local[i].y;
        const double y = std::sin(angle[k]) * local[i].x + std::cos(angle[k]) * local[i].y;
        to[i] = cv::Point2f(static_cast<float>((c[k].x + x + 0.5) * ss - 0.5),
                            static_cast<float>((c[k].y + y + 0.5) * ss - 0.5));
      }
      cv::Mat bgr;
      cv::cvtColor(paper, bgr, cv::COLOR_GRAY2BGR);
      cv::warpPerspective(bgr, big, cv::getPerspectiveTransform(from, to), big.size(),
                          cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
    }
    cv::Mat frame;
    cv::resize(big, frame, size, 0, 0, cv::INTER_AREA);
    w.write(frame);
  }
  w.release();
  TrackerOptions o;
  o.mode = TrackMode::kAruco;
  const TrackResult r =
      TrackVideo(path.string(), {{"four", std::nullopt, 4}, {"five", std::nullopt, 5}}, o);
  ASSERT_EQ(r.summary.frames_read, frames);
  const Errors e = Compare(r, truth);
  std::printf("[ synthetic aruco, 150 px tags ] RMSE %.3f px, %.3f px; swaps %d, missing %d\n",
              e.rmse_px[0], e.rmse_px[1], e.swaps, e.missing);
  EXPECT_EQ(e.swaps, 0);
  EXPECT_EQ(e.missing, 0);
  // Measured 0.064 and 0.066 px (MJPG at 640x480; the 42-pixel template is
  // coarser than these tags, 3.6 image pixels a template pixel).
  EXPECT_LT(e.rmse_px[0], 0.1);
  EXPECT_LT(e.rmse_px[1], 0.1);
  std::filesystem::remove_all(dir);
}

TEST(TrackerSyntheticTest, MotionModeKeepsIdentitiesThroughContact) {
  const auto dir = FreshDir("synth");
  const SyntheticClip clip = MakeCollisionClip(dir);
  TrackerOptions o;
  o.mode = TrackMode::kMotion;
  o.count = 2;
  const TrackResult r = TrackVideo(clip.path.string(), {{"blue", {}}, {"red", {}}}, o);
  const Errors e = Compare(r, clip.truth);
  std::printf(
      "[ synthetic motion ] RMSE blue %.3f px, red %.3f px; merged frames %d/%d; swaps %d\n",
      e.rmse_px[0], e.rmse_px[1], r.summary.merged_frames[0], r.summary.merged_frames[1], e.swaps);
  EXPECT_EQ(e.swaps, 0);
  EXPECT_EQ(e.missing, 0);
  EXPECT_LT(e.rmse_px[0], 1.0);
  EXPECT_LT(e.rmse_px[1], 1.0);
  std::filesystem::remove_all(dir);
}

TEST(TrackerSyntheticTest, DeterministicCsv) {
  const auto dir = FreshDir("synth");
  const SyntheticClip clip = MakeCollisionClip(dir, 12);
  Camera cam;
  cam.width_px = 320;
  cam.height_px = 240;
  cam.cx_px = 159.5;
  cam.cy_px = 119.5;
  auto run = [&] {
    TrackResult r = TrackVideo(clip.path.string(), Pucks(), TrackerOptions{});
    MapTracksToFloor(cam, 0.02, r);
    return TracksCsv({"blue", "red"}, r);
  };
  const std::string a = run();
  EXPECT_EQ(a, run());
  EXPECT_EQ(a.substr(0, a.find('\n')),
            "t_s,frame,vehicle,x_m,y_m,heading_deg,heading_source,u_px,v_px,quality");
  EXPECT_NE(a.find("\n0.040000,1,blue,"), std::string::npos) << a;
  // Headings from the direction of travel on the floor: blue moves right and
  // 0.2 px/frame down the image (= south), i.e. atan(-0.2/6) = -1.9 deg; red
  // moves left and up the image: 180 - atan(0.1/4) = 178.6 deg.
  TrackResult r = TrackVideo(clip.path.string(), Pucks(), TrackerOptions{});
  MapTracksToFloor(cam, 0.02, r);
  for (const Detection& p : r.points) {
    ASSERT_TRUE(p.heading_rad.has_value()) << p.frame;
    const double deg = *p.heading_rad * 180.0 / M_PI;
    if (p.vehicle == 0) {
      EXPECT_NEAR(deg, -1.9, 1.5) << p.frame;
    } else {
      EXPECT_NEAR(std::fabs(deg), 178.6, 1.5) << p.frame;
    }
  }
  std::filesystem::remove_all(dir);
}

// Phone video has a variable frame rate. Re-time the synthetic clip with a
// 0.52 s pause after frame 9 (a whole number of the source's 40 ms ticks;
// ffmpeg, H.264 with B-frames, MP4): the tracker must report the container's
// times, not frame index over a rate, the last (drained) frames included.
TEST(TrackerSyntheticTest, VariableFrameRateUsesContainerTime) {
  if (std::system("ffmpeg -version >/dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg not installed";
  const auto dir = FreshDir("vfr");
  const SyntheticClip clip = MakeCollisionClip(dir, 20);
  const auto vfr = dir / "vfr.mp4";
  const std::string cmd =
      "ffmpeg -v error -y -i " + clip.path.string() +
      " -vf \"setpts='if(lt(N,10),N*0.04,N*0.04+0.52)/TB'\" -fps_mode vfr -c:v libx264 -bf 2 "
      "-pix_fmt yuv420p -video_track_timescale 1000 " +
      vfr.string() + " >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "ffmpeg cannot encode H.264 here: " << cmd;
  const TrackResult r = TrackVideo(vfr.string(), Pucks(), TrackerOptions{});
  ASSERT_EQ(r.summary.frames_read, 20);
  for (const Detection& p : r.points) {
    const double expected = p.frame * 0.04 + (p.frame >= 10 ? 0.52 : 0.0);
    EXPECT_NEAR(p.t_s, expected, 1e-3) << "frame " << p.frame;
  }
  EXPECT_EQ(Compare(r, clip.truth).swaps, 0);
  std::filesystem::remove_all(dir);
}

// A vehicle described with a colour nothing in the clip has: followed by
// its looks instead, and the first warning says so, naming it (a colour
// described wrongly is never silent). A clip without it at all (the stub):
// never found, named, exit 2.
TEST(TrackerSyntheticTest, VehicleNeverFoundByItsColourIsNamed) {
  const auto dir = FreshDir("synth");
  const SyntheticClip clip = MakeCollisionClip(dir, 5);
  const TrackResult r = TrackVideo(
      clip.path.string(), {{"blue", ParseMarkerColor("blue")}, {"lime", ParseMarkerColor("green")}},
      TrackerOptions{});
  ASSERT_FALSE(r.summary.warnings.empty());
  EXPECT_NE(r.summary.warnings[0].find("vehicle 'lime' has no region of its marker colour"),
            std::string::npos)
      << r.summary.warnings[0];
  EXPECT_NE(r.summary.warnings[0].find("followed by its looks instead"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(TrackerSyntheticTest, SameColourTwiceIsAnError) {
  EXPECT_THROW(
      TrackVideo("unused.mp4", {{"a", ParseMarkerColor("red")}, {"b", ParseMarkerColor("red")}},
                 TrackerOptions{}),
      core::InputError);
}

TEST(TrackerSyntheticTest, ArucoIdsMustBePresentValidAndUnique) {
  auto expect_field = [](const std::vector<VehicleToTrack>& v, const std::string& field) {
    TrackerOptions o;
    o.mode = TrackMode::kAruco;
    try {
      TrackVideo("unused.mp4", v, o);
      ADD_FAILURE() << "expected InputError for " << field;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expect_field({{"a", std::nullopt, 1}, {"b", std::nullopt, -1}}, "vehicles[1].marker.aruco_id");
  expect_field({{"a", std::nullopt, 50}, {"b", std::nullopt, 2}}, "vehicles[0].marker.aruco_id");
  expect_field({{"a", std::nullopt, 3}, {"b", std::nullopt, 3}}, "vehicles[1].marker.aruco_id");
}

// ------------------------------------------------------------ bad video files

TEST(TrackerBadInputTest, MissingFile) {
  try {
    TrackVideo("/nonexistent/clip.mp4", Pucks(), TrackerOptions{});
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/clip.mp4");
    EXPECT_NE(e.message().find("no such video file"), std::string::npos);
  }
}

TEST(TrackerBadInputTest, NotAVideo) {
  const auto dir = FreshDir("bad");
  const auto path = dir / "notes.mp4";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("these are not the frames you are looking for\n", f);
  std::fclose(f);
  EXPECT_THROW(TrackVideo(path.string(), Pucks(), TrackerOptions{}), core::InputError);
  std::filesystem::remove_all(dir);
}

// ------------------------------------------------------------ real footage

struct HandMarks {
  TrkProject project;
  // frame -> [blue, red] in OpenCV pixel convention
  std::map<int, std::array<cv::Point2d, 2>> marks;
};

HandMarks LoadHandMarks() {
  HandMarks h;
  TrkOptions o;
  o.length_unit = "cm";
  h.project = LoadTrk(kPucksTrk.string(), o);
  const TrkTrack* tracks[2] = {h.project.FindTrack("blue puck"), h.project.FindTrack("red puck")};
  for (int v = 0; v < 2; ++v) {
    for (const TrkPoint& p : tracks[v]->points) {
      h.marks[p.frame][v] = {p.x_px - kTrackerPixelOffsetPx, p.y_px - kTrackerPixelOffsetPx};
    }
  }
  return h;
}

struct MarkErrors {
  double rmse_px[2] = {0, 0};
  int compared[2] = {0, 0};
  int swaps = 0;
};

MarkErrors CompareToMarks(const TrackResult& r, const HandMarks& h) {
  MarkErrors e;
  double se[2] = {0, 0};
  for (const Detection& p : r.points) {
    const auto it = h.marks.find(p.frame);
    if (it == h.marks.end()) continue;
    EXPECT_TRUE(p.found()) << "vehicle " << p.vehicle << " missing at marked frame " << p.frame;
    if (!p.found()) continue;
    const cv::Point2d got(p.u_px, p.v_px);
    const cv::Point2d own = it->second[p.vehicle], other = it->second[1 - p.vehicle];
    if (cv::norm(got - other) < cv::norm(got - own)) ++e.swaps;
    se[p.vehicle] += (got - own).dot(got - own);
    ++e.compared[p.vehicle];
  }
  for (int v = 0; v < 2; ++v) e.rmse_px[v] = std::sqrt(se[v] / std::max(1, e.compared[v]));
  return e;
}

TEST(TrackerRealTest, ColorModeMatchesHandMarks) {
  const HandMarks h = LoadHandMarks();
  const TrackResult r = TrackVideo(kPucksVideo.string(), Pucks(), TrackerOptions{});
  const MarkErrors e = CompareToMarks(r, h);
  std::printf(
      "[ pucks color ] RMSE vs Tracker hand marks: blue %.2f px, red %.2f px (%d+%d marks); swaps "
      "%d; %s\n",
      e.rmse_px[0], e.rmse_px[1], e.compared[0], e.compared[1], e.swaps,
      r.summary.BriefReport().c_str());
  EXPECT_EQ(e.compared[0], 8);
  EXPECT_EQ(e.compared[1], 8);
  EXPECT_EQ(e.swaps, 0);
  EXPECT_LE(e.rmse_px[0], 2.0);
  EXPECT_LE(e.rmse_px[1], 2.0);
}

TEST(TrackerRealTest, MotionModeMatchesHandMarks) {
  const HandMarks h = LoadHandMarks();
  TrackerOptions o;
  o.mode = TrackMode::kMotion;
  // Unmarked objects are numbered left to right at the first clean frame:
  // blue (x ~ 50 px) comes before red (x ~ 194 px).
  const TrackResult r = TrackVideo(kPucksVideo.string(), {{"blue", {}}, {"red", {}}}, o);
  const MarkErrors e = CompareToMarks(r, h);
  std::printf(
      "[ pucks motion ] RMSE vs Tracker hand marks: blue %.2f px, red %.2f px; swaps %d; %s\n",
      e.rmse_px[0], e.rmse_px[1], e.swaps, r.summary.BriefReport().c_str());
  EXPECT_EQ(e.swaps, 0);
  EXPECT_LE(e.rmse_px[0], 2.0);
  EXPECT_LE(e.rmse_px[1], 2.0);
}

// The clip's last frame is a title card: no puck there, and the tracker says
// so instead of inventing a position. And every frame has its container time,
// the last ones included (OpenCV alone reports 0 for them).
TEST(TrackerRealTest, TimestampsAndHonestGaps) {
  const HandMarks h = LoadHandMarks();
  const TrackResult r = TrackVideo(kPucksVideo.string(), Pucks(), TrackerOptions{});
  ASSERT_EQ(r.summary.frames_read, 33);
  double previous = -1;
  for (const Detection& p : r.points) {
    // 29.97 fps: Tracker's delta_t is the same frame interval.
    EXPECT_NEAR(p.t_s, p.frame * h.project.delta_t_s, 1e-4) << p.frame;
    EXPECT_GE(p.t_s, previous);
    previous = p.t_s;
  }
  for (const Detection& p : r.points) {
    if (p.frame == 32) {
      EXPECT_EQ(p.quality, TrackQuality::kGap);
    }
  }
  ASSERT_FALSE(r.summary.gaps.empty());
  EXPECT_EQ(r.summary.gaps.back().first_frame, 32);
}

// Physics on the tracked floor positions: equal masses on an air table, so
// the centre of mass moves at constant velocity through the collision, along
// the x axis the project's author chose.
TEST(TrackerRealTest, CentreOfMassMovesUniformlyOnTheFloor) {
  const HandMarks h = LoadHandMarks();
  TrackResult r = TrackVideo(kPucksVideo.string(), Pucks(), TrackerOptions{});
  MapTracksToFloor({h.project, r.summary.width_px, r.summary.height_px}, 0.02, r);
  std::map<int, std::array<std::optional<Point2>, 2>> by_frame;
  for (const Detection& p : r.points) {
    if (p.quality == TrackQuality::kOk) by_frame[p.frame][p.vehicle] = p.floor_m;
  }
  std::vector<double> t, x, y;
  for (const auto& [f, both] : by_frame) {
    if (!both[0] || !both[1]) continue;
    t.push_back(f * h.project.delta_t_s);
    x.push_back((both[0]->x + both[1]->x) / 2);
    y.push_back((both[0]->y + both[1]->y) / 2);
  }
  ASSERT_GT(t.size(), 20u);
  // Straight-line fit x(t).
  const double n = static_cast<double>(t.size());
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sx += x[i];
    stt += t[i] * t[i];
    stx += t[i] * x[i];
  }
  const double slope = (n * stx - st * sx) / (n * stt - st * st);
  const double icept = (sx - slope * st) / n;
  double worst = 0, worst_y = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    worst = std::max(worst, std::fabs(x[i] - (icept + slope * t[i])));
    worst_y = std::max(worst_y, std::fabs(y[i]));
  }
  std::printf(
      "[ pucks floor ] centre of mass: %.4f m/s along x, worst deviation %.2f mm, |y| <= %.2f mm\n",
      slope, worst * 1000, worst_y * 1000);
  EXPECT_GT(slope, 0.1);
  EXPECT_LT(worst, 0.003);  // ~1 px
  EXPECT_LT(worst_y, 0.005);
}

// Side by side: OpenCV's CSRT tracker (contrib), started from crashlab's first
// detection, against crashlab's colour tracker, both on the hand marks.
// Timings are printed, never asserted.
TEST(TrackerRealTest, CsrtSideBySide) {
  const HandMarks h = LoadHandMarks();
  const auto t0 = std::chrono::steady_clock::now();
  const TrackResult ours = TrackVideo(kPucksVideo.string(), Pucks(), TrackerOptions{});
  const double ours_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const MarkErrors ours_e = CompareToMarks(ours, h);

  // CSRT: one tracker per puck, box from crashlab's frame-0 detection.
  testing::CsrtRun csrt = testing::RunCsrt(kPucksVideo.string(), ours, 2);
  ASSERT_TRUE(csrt.opened);
  TrackResult& theirs = csrt.tracks;
  const double csrt_s = csrt.seconds;
  const int frames = ours.summary.frames_read;
  // The last frame is a title card; CSRT reports a box anyway. Compare on the
  // marked frames only (the same for both).
  MarkErrors theirs_e;
  {
    ::testing::ScopedTrace trace(__FILE__, __LINE__, "CSRT");
    double se[2] = {0, 0};
    for (const Detection& p : theirs.points) {
      const auto it = h.marks.find(p.frame);
      if (it == h.marks.end() || !p.found()) continue;
      const cv::Point2d d = cv::Point2d(p.u_px, p.v_px) - it->second[p.vehicle];
      const cv::Point2d o = cv::Point2d(p.u_px, p.v_px) - it->second[1 - p.vehicle];
      if (cv::norm(o) < cv::norm(d)) ++theirs_e.swaps;
      se[p.vehicle] += d.dot(d);
      ++theirs_e.compared[p.vehicle];
    }
    for (int v = 0; v < 2; ++v)
      theirs_e.rmse_px[v] = std::sqrt(se[v] / std::max(1, theirs_e.compared[v]));
  }
  std::printf(
      "[ pucks side by side ] crashlab color: RMSE blue %.2f px, red %.2f px, swaps %d, %.0f "
      "frames/s (both pucks, "
      "whole pipeline incl. decoding)\n"
      "[ pucks side by side ] OpenCV CSRT:    RMSE blue %.2f px, red %.2f px, swaps %d (%d+%d "
      "marks), %.0f frames/s "
      "(two trackers, decoding excluded)\n",
      ours_e.rmse_px[0], ours_e.rmse_px[1], ours_e.swaps, frames / ours_s, theirs_e.rmse_px[0],
      theirs_e.rmse_px[1], theirs_e.swaps, theirs_e.compared[0], theirs_e.compared[1],
      frames / csrt_s);
  EXPECT_EQ(ours_e.swaps, 0);
  EXPECT_GT(theirs_e.compared[0] + theirs_e.compared[1], 0);
}

}  // namespace
}  // namespace crashlab::video

// `crashlab track` end to end: outputs, and bad input giving exit code 2 with
// a message that names the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/e2e/e2e_util.h"
#include "tests/video/video_test_util.h"
#include "video/camera.h"
#include "video/trk.h"

namespace crashlab::video {
namespace {

using e2e::ReadFile;
using e2e::RunCrashlab;
using e2e::TempDir;
using e2e::WriteFile;
using testing::kPucksTrk;
using testing::kPucksVideo;

const char* kPucksVehicles =
    "vehicles:\n"
    "  - {name: blue, mass_kg: 0.05, marker: {color: blue}}\n"
    "  - {name: red, mass_kg: 0.05, marker: {color: red}}\n";

std::string Abs(const std::filesystem::path& p) { return std::filesystem::absolute(p).string(); }

int CountLinesWith(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos;
       pos = text.find(needle, pos + 1))
    ++n;
  return n;
}

TEST(TrackCliTest, PucksWithTrkCalibrationAndOverlay) {
  const auto dir = TempDir("track");
  WriteFile(dir / "pucks.yaml", kPucksVehicles);
  const auto r = RunCrashlab("track " + Abs(kPucksVideo) + " --trk " + Abs(kPucksTrk) +
                             " --trk-unit cm --vehicles " + (dir / "pucks.yaml").string() +
                             " --mode color --out " + (dir / "out").string() + " --overlay");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = ReadFile(dir / "out" / "tracks.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t_s,frame,vehicle,x_m,y_m,heading_deg,heading_source,u_px,v_px,quality");
  EXPECT_EQ(CountLinesWith(csv, "\n"), 1 + 33 * 2);
  // The title card at the end: reported on stderr and in the file.
  EXPECT_NE(r.output.find("vehicle 'red' not found in frames 32-32"), std::string::npos)
      << r.output;
  EXPECT_NE(csv.find("1.067734,32,red,,,,,,,gap"), std::string::npos) << csv;
  EXPECT_GT(std::filesystem::file_size(dir / "out" / "overlay.mp4"), 1000u);
  // No temporary files left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir / "out")) {
    EXPECT_TRUE(e.path().filename() == "tracks.csv" || e.path().filename() == "tracks.json" ||
                e.path().filename() == "overlay.mp4")
        << e.path();
  }
  // Rerun: byte-identical tracks.
  const auto again = RunCrashlab("track " + Abs(kPucksVideo) + " --trk " + Abs(kPucksTrk) +
                                 " --trk-unit cm --vehicles " + (dir / "pucks.yaml").string() +
                                 " --out " + (dir / "again").string() + " -q");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ReadFile(dir / "again" / "tracks.csv"), csv);
}

TEST(TrackCliTest, TrkWithoutUnitIsAnError) {
  const auto dir = TempDir("track");
  WriteFile(dir / "pucks.yaml", kPucksVehicles);
  const auto r =
      RunCrashlab("track " + Abs(kPucksVideo) + " --trk " + Abs(kPucksTrk) + " --vehicles " +
                  (dir / "pucks.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--trk-unit"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "tracks.csv"));
}

TEST(TrackCliTest, NeedsExactlyOneCalibration) {
  const auto dir = TempDir("track");
  WriteFile(dir / "pucks.yaml", kPucksVehicles);
  const auto r = RunCrashlab("track clip.mp4 --vehicles " + (dir / "pucks.yaml").string() +
                             " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("give --camera camera.yaml or --trk"), std::string::npos) << r.output;
}

TEST(TrackCliTest, UnknownColourNamesFileAndField) {
  const auto dir = TempDir("track");
  WriteFile(
      dir / "v.yaml",
      "vehicles:\n  - {name: a, marker: {color: blue}}\n  - {name: b, marker: {color: teal}}\n");
  WriteFile(dir / "camera.yaml", "");
  const auto r =
      RunCrashlab("track clip.mp4 --camera " + (dir / "camera.yaml").string() + " --vehicles " +
                  (dir / "v.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("v.yaml:3: vehicles[1].marker.color: unknown colour 'teal'"),
            std::string::npos)
      << r.output;
}

TEST(TrackCliTest, ArucoModeNeedsOneIdPerVehicleNamedInTheFile) {
  const auto dir = TempDir("track");
  WriteFile(dir / "camera.yaml", "");
  WriteFile(dir / "none.yaml",
            "vehicles:\n  - {name: a, marker: {aruco_id: 1}}\n  - {name: b, marker: {color: "
            "blue}}\n");
  const auto none = RunCrashlab("track clip.mp4 --mode aruco --camera " +
                                (dir / "camera.yaml").string() + " --vehicles " +
                                (dir / "none.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("none.yaml:3: vehicles[1].marker.aruco_id: vehicle 'b' has no ArUco "
                             "id"),
            std::string::npos)
      << none.output;
  WriteFile(dir / "twice.yaml",
            "vehicles:\n  - {name: a, marker: {aruco_id: 4}}\n  - {name: b, marker: {aruco_id: "
            "4}}\n");
  const auto twice = RunCrashlab(
      "track clip.mp4 --mode aruco --camera " + (dir / "camera.yaml").string() + " --vehicles " +
      (dir / "twice.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(twice.exit_code, 2) << twice.output;
  EXPECT_NE(twice.output.find("twice.yaml:3: vehicles[1].marker.aruco_id: vehicles 'a' and 'b' "
                              "share ArUco id 4"),
            std::string::npos)
      << twice.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(TrackCliTest, MissingVideo) {
  const auto dir = TempDir("track");
  WriteFile(dir / "pucks.yaml", kPucksVehicles);
  const auto r = RunCrashlab("track " + (dir / "nope.mp4").string() + " --trk " + Abs(kPucksTrk) +
                             " --trk-unit cm --vehicles " + (dir / "pucks.yaml").string() +
                             " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nope.mp4: no such video file"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "tracks.csv"));
}

TEST(TrackCliTest, NotAVideo) {
  const auto dir = TempDir("track");
  WriteFile(dir / "pucks.yaml", kPucksVehicles);
  WriteFile(dir / "clip.mp4", kPucksVehicles);  // text, named like a video
  const auto r = RunCrashlab("track " + (dir / "clip.mp4").string() + " --trk " + Abs(kPucksTrk) +
                             " --trk-unit cm --vehicles " + (dir / "pucks.yaml").string() +
                             " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot decode"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "tracks.csv"));
}

// A Tracker project given as the clip: the video it names, beside it, and
// its calibration.
TEST(TrackCliTest, ProjectAsTheClip) {
  const auto dir = TempDir("track");
  WriteFile(dir / "pucks.yaml", kPucksVehicles);
  const auto r = RunCrashlab("track " + Abs(kPucksTrk) + " --trk-unit cm --vehicles " +
                             (dir / "pucks.yaml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "tracks.csv"));
}

// A copy of the clip cut to 25 kB of its 38.8 kB (the index is at the front,
// so the first half still decodes): the run fails and writes nothing; with
// --keep-truncated the frames up to the cut are tracked and kept, the cut
// flagged in the file, and a warning says so.
TEST(TrackCliTest, TruncatedVideoFailsOrKeepsTracksOnRequest) {
  const auto dir = TempDir("track");
  WriteFile(dir / "pucks.yaml", kPucksVehicles);
  const std::string bytes = ReadFile(kPucksVideo);
  ASSERT_EQ(bytes.size(), 38811u);
  WriteFile(dir / "cut.mp4", bytes.substr(0, 25000));
  const std::string args = "track " + (dir / "cut.mp4").string() + " --trk " + Abs(kPucksTrk) +
                           " --trk-unit cm --vehicles " + (dir / "pucks.yaml").string() +
                           " --out " + (dir / "out").string();
  const auto failed = RunCrashlab(args);
  EXPECT_EQ(failed.exit_code, 2) << failed.output;
  EXPECT_NE(failed.output.find("cut short or damaged"), std::string::npos) << failed.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << failed.output;
  const auto r = RunCrashlab(args + " --keep-truncated");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning"), std::string::npos) << r.output;
  const std::string csv = ReadFile(dir / "out" / "tracks.csv");
  EXPECT_EQ(CountLinesWith(csv, ",truncated\n"), 2) << csv;
  EXPECT_GE(CountLinesWith(csv, ",ok\n"), 20) << csv;
  // Cut in the middle of the header: nothing decodes at all.
  WriteFile(dir / "stub.mp4", bytes.substr(0, 1000));
  const auto stub =
      RunCrashlab("track " + (dir / "stub.mp4").string() + " --trk " + Abs(kPucksTrk) +
                  " --trk-unit cm --vehicles " + (dir / "pucks.yaml").string() + " --out " +
                  (dir / "out2").string());
  EXPECT_EQ(stub.exit_code, 2) << stub.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out2" / "tracks.csv"));
}

TEST(TrackCliTest, VehicleNeverFoundIsNamedAndNothingWritten) {
  const auto dir = TempDir("track");
  WriteFile(dir / "v.yaml",
            "vehicles:\n  - {name: blue, marker: {color: blue}}\n  - {name: plum, marker: {color: "
            "purple}}\n");
  const auto r = RunCrashlab("track " + Abs(kPucksVideo) + " --trk " + Abs(kPucksTrk) +
                             " --trk-unit cm --vehicles " + (dir / "v.yaml").string() + " --out " +
                             (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("vehicle 'plum' was never found"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "tracks.csv"));
}

TEST(TrackCliTest, CameraFileCalibration) {
  // A camera that does not match the video's size is refused.
  const auto dir = TempDir("track");
  WriteFile(dir / "pucks.yaml", kPucksVehicles);
  WriteFile(dir / "camera.yaml",
            "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
            "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., "
            "0., 319.5, 0., "
            "500., 239.5, 0., 0., 1. ]\n"
            "camera_from_world_rotation: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   "
            "data: [ 1., 0., 0., "
            "0., -1., 0., 0., 0., -1. ]\n"
            "camera_from_world_translation_m: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n  "
            " data: [ 0., 0., "
            "1. ]\n");
  const auto r = RunCrashlab(
      "track " + Abs(kPucksVideo) + " --camera " + (dir / "camera.yaml").string() + " --vehicles " +
      (dir / "pucks.yaml").string() + " --mode motion --count 2 --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the camera is for 640x480 images but the video is 320x240"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));

  // The camera built from the .trk calibration, through camera.yaml, gives the
  // same floor positions as the .trk itself, on the plane the .trk calibrates:
  // the pucks' tops (height_m 0.07, the default). Through a camera, positions
  // are mapped to that plane, so the camera is raised by the pucks' height,
  // seeing the plane z = 0.07 m exactly as the .trk's camera sees z = 0.
  TrkOptions o;
  o.length_unit = "cm";
  Camera trk_camera = CameraFromTrk(LoadTrk(kPucksTrk.string(), o), 3, 320, 240);
  const double puck_height_m = 0.07;
  for (int i = 0; i < 3; ++i)  // t' = t - R (0, 0, h): the centre h higher
    trk_camera.translation_camera_from_world_m[i] -=
        trk_camera.rotation_camera_from_world[3 * i + 2] * puck_height_m;
  SaveCamera(dir / "trk_camera.yaml", trk_camera);
  const std::string common =
      Abs(kPucksVideo) + " --vehicles " + (dir / "pucks.yaml").string() + " -q --out ";
  const auto via_camera = RunCrashlab("track " + common + (dir / "cam").string() + " --camera " +
                                      (dir / "trk_camera.yaml").string());
  const auto via_trk = RunCrashlab("track " + common + (dir / "trk").string() + " --trk " +
                                   Abs(kPucksTrk) + " --trk-unit cm");
  ASSERT_EQ(via_camera.exit_code, 0) << via_camera.output;
  ASSERT_EQ(via_trk.exit_code, 0) << via_trk.output;
  std::istringstream a(ReadFile(dir / "cam" / "tracks.csv")),
      b(ReadFile(dir / "trk" / "tracks.csv"));
  std::string la, lb;
  int rows = 0;
  auto field = [](const std::string& line, int i) {
    std::istringstream s(line);
    std::string f;
    for (int k = 0; k <= i; ++k) std::getline(s, f, ',');
    return std::stod(f);
  };
  while (std::getline(a, la) && std::getline(b, lb)) {
    ++rows;
    if (rows == 1 || la.find(",ok") == std::string::npos) continue;
    // t_s,frame,vehicle,x_m,y_m,...: x_m and y_m agree to the 1 um they are written with.
    EXPECT_NEAR(field(la, 3), field(lb, 3), 1.5e-6) << la << " vs " << lb;
    EXPECT_NEAR(field(la, 4), field(lb, 4), 1.5e-6) << la << " vs " << lb;
  }
  EXPECT_EQ(rows, 1 + 33 * 2);
}

}  // namespace
}  // namespace crashlab::video

// `crashlab track` end to end: outputs, and bad input giving exit code 2 with
// a message that names the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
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
using testing::kRealDir;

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

// The red puck described as green: colour mode follows a static speck of
// green near the scale bar, and says so, naming it (never silently wrong).
// (Described as yellow, its nearest named hue: the red puck is followed.)
TEST(TrackCliTest, ColourDescribedWronglyIsWarnedOf) {
  const auto dir = TempDir("track");
  for (const std::string colour : {"green"}) {
    WriteFile(dir / "v.yaml",
              "vehicles:\n  - {name: blue, length_m: 0.1, width_m: 0.1, marker: {color: blue}}\n"
              "  - {name: plum, length_m: 0.1, width_m: 0.1, marker: {color: " +
                  colour + "}}\n");
    const auto r = RunCrashlab("track " + Abs(kPucksVideo) + " --trk " + Abs(kPucksTrk) +
                               " --trk-unit cm --vehicles " + (dir / "v.yaml").string() +
                               " --out " + (dir / colour).string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("warning: vehicle 'plum'"), std::string::npos) << colour << r.output;
    const auto json = nlohmann::json::parse(ReadFile(dir / colour / "tracks.json"));
    ASSERT_FALSE(json["warnings"].empty()) << colour;
    EXPECT_NE(json["warnings"][0].get<std::string>().find("'plum'"), std::string::npos);
  }
}

// The elastic-or-inelastic bundle: in its first frame one puck is cut by the
// picture's edge. With names of the teacher's own (no start from the hand
// marks), each puck is started in the first frame where it is whole: the cut
// one's earlier rows are gaps, never a guess; rows of a puck reaching past
// the edge are flagged "border"; both sizes are measured and said. The two
// look alike, so they are named left to right where both are whole (the
// whole one waits for the cut one, then is followed back): a note says so,
// and a warning when their masses differ, for then a swap changes the answer.
TEST(TrackCliTest, PuckCutByTheEdgeStartsWhereItIsWhole) {
  const auto dir = TempDir("track");
  const std::string trz =
      Abs(kRealDir / "collision_elastic_inelastic" / "collision_elastic_inelastic.trz");
  for (const std::string right_mass : {"1.0", "1.35"}) {
    WriteFile(dir / "v.yaml",
              "vehicles:\n"
              "  - {name: left, mass_kg: 1.0, length_m: 0.19, width_m: 0.19, "
              "marker: {color: green}}\n"
              "  - {name: right, mass_kg: " +
                  right_mass + ", length_m: 0.19, width_m: 0.19, marker: {color: green}}\n");
    const auto out = dir / right_mass;
    const auto r = RunCrashlab("track " + trz + " --vehicles " + (dir / "v.yaml").string() +
                               " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("across in the picture, 0.190 m stated"), std::string::npos)
        << r.output;
    const std::string csv = ReadFile(out / "tracks.csv");
    // Frame 0: the whole puck (on the right: "right") found, the cut one
    // ("left") not: it is started in frame 4, where it is whole, and followed
    // back from there while three quarters of it show (frame 3, "border"
    // where it reaches past the edge), never onto the padding.
    EXPECT_NE(csv.find("0.000000,0,right,0.3"), std::string::npos) << csv.substr(0, 400);
    EXPECT_NE(csv.find("0.000000,0,left,,,,,,,gap"), std::string::npos) << csv.substr(0, 400);
    EXPECT_NE(csv.find(",1,left,,,,,,,gap"), std::string::npos) << csv.substr(0, 600);
    EXPECT_EQ(csv.find(",3,left,,"), std::string::npos) << csv.substr(0, 600);
    EXPECT_GE(CountLinesWith(csv, ",border"), 1);
    const bool differ = right_mass != "1.0";
    const auto json = nlohmann::json::parse(ReadFile(out / "tracks.json"));
    std::string warnings;
    for (const auto& w : json["warnings"]) warnings += w.get<std::string>() + "\n";
    EXPECT_EQ(warnings.find("differ in mass (1 and 1.35 kg)") != std::string::npos, differ)
        << warnings;
    EXPECT_EQ(r.output.find("named in the file's order from left to right") != std::string::npos,
              true)
        << r.output;
  }
}

// Named like the project's tracks, whose marks begin after the first frame
// (so the pucks are found, not started at a mark): the marks say which
// look-alike is which. Tracker's "mass A" is the puck entering from the left.
TEST(TrackCliTest, HandMarksTellLookAlikesApart) {
  const auto dir = TempDir("track");
  const std::string trz =
      Abs(kRealDir / "collision_elastic_inelastic" / "collision_elastic_inelastic.trz");
  const auto r =
      RunCrashlab("track " + trz + " --vehicles " + Abs("datasets/vehicles/elastic-pucks.yaml") +
                  " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("told from the others by the project's hand marks"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("differ in mass"), std::string::npos) << r.output;
  const std::string csv = ReadFile(dir / "out" / "tracks.csv");
  EXPECT_NE(csv.find("0.000000,0,mass A,,,,,,,gap"), std::string::npos) << csv.substr(0, 400);
  EXPECT_NE(csv.find("0.000000,0,mass B,0.3"), std::string::npos) << csv.substr(0, 400);
}

// The tethered bundle with names of the teacher's own: the striker turns
// white in a bright patch, so its colour region is cut short; found together
// with the target, a look-alike stated alike, it takes the target's measured
// size rather than the stated one, whatever that is (a hint).
TEST(TrackCliTest, LookAlikesTakeTheSizeMeasuredOnTheLargest) {
  const auto dir = TempDir("track");
  const std::string trz = Abs(kRealDir / "collision_tethered" / "collision_tethered.trz");
  for (const std::string diameter : {"0.19", "0.2185", "0.1615"}) {
    WriteFile(dir / "v.yaml",
              "vehicles:\n"
              "  - {name: striker, body: puck, diameter_m: " +
                  diameter +
                  ", height_m: 0.03, marker: {color: green}}\n"
                  "  - {name: target, body: puck, diameter_m: " +
                  diameter + ", height_m: 0.03, marker: {color: green}}\n");
    const auto r = RunCrashlab("track " + trz + " --vehicles " + (dir / "v.yaml").string() +
                               " --out " + (dir / "out").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("striker: 0.168 m across in the picture"), std::string::npos)
        << diameter << ": " << r.output;
    EXPECT_NE(r.output.find("target: 0.168 m across in the picture"), std::string::npos)
        << diameter << ": " << r.output;
  }
}

// --init at a frame: the puck is followed from there on and back; a frame outside the
// clip, or a vehicle given twice, is refused naming --init, nothing written.
TEST(TrackCliTest, InitAtAFrame) {
  const auto dir = TempDir("track");
  WriteFile(dir / "v.yaml",
            "vehicles:\n"
            "  - {name: A, length_m: 0.19, width_m: 0.19, marker: {color: green}}\n"
            "  - {name: B, length_m: 0.19, width_m: 0.19, marker: {color: green}}\n");
  const std::string trz =
      Abs(kRealDir / "collision_elastic_inelastic" / "collision_elastic_inelastic.trz");
  const std::string base = "track " + trz + " --vehicles " + (dir / "v.yaml").string();
  const auto ok = RunCrashlab(base + " --init A:150,367@6 --out " + (dir / "ok").string());
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const std::string csv = ReadFile(dir / "ok" / "tracks.csv");
  // Followed from its key frame forward and, as Tracker does, backward:
  // frame 5 has its row; frame 0, where it is cut off, none.
  EXPECT_EQ(csv.find(",5,A,,"), std::string::npos) << csv.substr(0, 800);
  EXPECT_NE(csv.find(",0,A,,,,,,,gap"), std::string::npos) << csv.substr(0, 400);
  EXPECT_NE(csv.find(",6,A,"), std::string::npos);
  EXPECT_EQ(csv.find(",6,A,,"), std::string::npos);
  for (const std::string& bad :
       {std::string("A:150,367@13"), std::string("A:150,367@-1"), std::string("A:150,367@x")}) {
    const auto r = RunCrashlab(base + " --init " + bad + " --out " + (dir / "bad").string());
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--init"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  }
  const auto twice =
      RunCrashlab(base + " --init A:150,367@6 --init A:100,300 --out " + (dir / "bad").string());
  EXPECT_EQ(twice.exit_code, 2) << twice.output;
  EXPECT_NE(twice.output.find("given twice"), std::string::npos) << twice.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
}

// Vehicles named the teacher's way start from differently named hand marks
// by --init-from-trk VEHICLE=TRACK, exactly as vehicles named like the tracks
// do; a mapping to a track the project lacks, a malformed pair or an unknown
// vehicle is exit 2 naming the flag, nothing written.
TEST(TrackCliTest, InitFromTrkMapsOtherNames) {
  const auto dir = TempDir("track");
  WriteFile(dir / "named.yaml",
            "vehicles:\n"
            "  - {name: mass A, length_m: 0.19, width_m: 0.19, marker: {color: green}}\n"
            "  - {name: mass B, length_m: 0.19, width_m: 0.19, marker: {color: green}}\n");
  WriteFile(dir / "own.yaml",
            "vehicles:\n"
            "  - {name: striker, length_m: 0.19, width_m: 0.19, marker: {color: green}}\n"
            "  - {name: target, length_m: 0.19, width_m: 0.19, marker: {color: green}}\n");
  const std::string trz = Abs(kRealDir / "collision_tethered" / "collision_tethered.trz");
  const auto named = RunCrashlab("track " + trz + " --vehicles " + (dir / "named.yaml").string() +
                                 " --init-from-trk --out " + (dir / "named").string());
  ASSERT_EQ(named.exit_code, 0) << named.output;
  const std::string own_base = "track " + trz + " --vehicles " + (dir / "own.yaml").string();
  const auto own = RunCrashlab(own_base +
                               " --init-from-trk 'striker=mass A' --init-from-trk 'target=mass B'"
                               " --out " +
                               (dir / "own").string());
  ASSERT_EQ(own.exit_code, 0) << own.output;
  EXPECT_NE(own.output.find("striker ('mass A') (frame 0)"), std::string::npos) << own.output;
  // The same rows, names aside.
  std::string a = ReadFile(dir / "named" / "tracks.csv"), b = ReadFile(dir / "own" / "tracks.csv");
  for (const auto& [from, to] : {std::pair<std::string, std::string>{",striker,", ",mass A,"},
                                 std::pair<std::string, std::string>{",target,", ",mass B,"}}) {
    for (std::size_t at = b.find(from); at != std::string::npos; at = b.find(from, at))
      b.replace(at, from.size(), to);
  }
  EXPECT_EQ(a, b);
  for (const std::string& bad : {std::string("'striker=mass C'"), std::string("striker"),
                                 std::string("'nobody=mass A'"), std::string("=mass A")}) {
    const auto r =
        RunCrashlab(own_base + " --init-from-trk " + bad + " --out " + (dir / "bad").string());
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("--init-from-trk"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  }
  const auto lacking =
      RunCrashlab(own_base + " --init-from-trk 'striker=mass C' --out " + (dir / "bad").string());
  EXPECT_NE(lacking.output.find("its marked tracks: 'mass A', 'mass B'"), std::string::npos)
      << lacking.output;
}

// A size stated far from the one in the picture is said, naming the vehicle
// (the tethered pucks, about 0.19 m, stated as 0.12 m).
TEST(TrackCliTest, SizeUnlikeTheStatedOneIsWarnedOf) {
  const auto dir = TempDir("track");
  WriteFile(dir / "v.yaml",
            "vehicles:\n"
            "  - {name: P, length_m: 0.13, width_m: 0.13, marker: {color: green}}\n"
            "  - {name: Q, length_m: 0.13, width_m: 0.13, marker: {color: green}}\n");
  const std::string trz = Abs(kRealDir / "collision_tethered" / "collision_tethered.trz");
  const auto r = RunCrashlab("track " + trz + " --vehicles " + (dir / "v.yaml").string() +
                             " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: vehicle '"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("m across in the picture but 0.130 m is stated"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace crashlab::video

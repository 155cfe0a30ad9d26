// Clips as teachers bring them (video/clip.h, video/trz.h): image sequences in
// their three spellings, Tracker bundles, and the errors for each kind of bad
// input; the real tethered-puck bundle tracked against its hand marks.
#include "video/clip.h"

#include <gtest/gtest.h>
#include <zip.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "pipeline/track.h"
#include "tests/e2e/e2e_util.h"
#include "tests/video/video_test_util.h"
#include "video/tracker.h"
#include "video/trz.h"

namespace crashlab::video {
namespace {
namespace fs = std::filesystem;
using e2e::RunCrashlab;
using e2e::TempDir;
using e2e::WriteFile;

// Frame k: a grey floor and a red disc moving 4 px a frame to the right.
cv::Mat Frame(int k) {
  cv::Mat m(120, 160, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::circle(m, {30 + 4 * k, 60}, 10, cv::Scalar(0, 0, 230), -1);
  return m;
}

std::vector<uchar> Jpeg(int k) {
  std::vector<uchar> bytes;
  cv::imencode(".png", Frame(k), bytes);
  return bytes;
}

void WriteSequence(const fs::path& dir, const std::string& stem, int frames) {
  fs::create_directories(dir);
  for (int k = 0; k < frames; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "%s%03d.png", stem.c_str(), k);
    cv::imwrite((dir / name).string(), Frame(k));
  }
}

std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ClipTest, ImageSequenceInItsThreeSpellings) {
  const fs::path dir = TempDir("clip_seq");
  WriteSequence(dir / "frames", "img", 12);
  for (const std::string& path :
       {(dir / "frames" / "img%03d.png").string(), (dir / "frames" / "img000.png").string(),
        (dir / "frames").string()}) {
    ClipSource s(path);
    s.frame_interval_s = 0.04;
    const ClipInfo info = ProbeClip(s);
    EXPECT_TRUE(info.image_sequence) << path;
    EXPECT_EQ(info.frames, 12) << path;
    EXPECT_EQ(info.width_px, 160);
    EXPECT_NE(info.time_source.find("40.000 ms"), std::string::npos) << info.time_source;
  }
  // From the fourth image on, as a numbered first image names it.
  ClipSource later((dir / "frames" / "img003.png").string());
  later.frame_interval_s = 0.04;
  EXPECT_EQ(ProbeClip(later).frames, 9);
}

TEST(ClipTest, ImageSequenceTracksWithFrameTimes) {
  const fs::path dir = TempDir("clip_track");
  WriteSequence(dir, "f", 10);
  ClipSource s((dir / "f%03d.png").string());
  s.frame_interval_s = 0.05;
  TrackerOptions o;
  const TrackResult r = TrackVideo(s, {{"red", ParseMarkerColor("red")}}, o);
  ASSERT_EQ(r.points.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(r.points[k].t_s, 0.05 * k, 1e-12);
    EXPECT_NEAR(r.points[k].u_px, 30 + 4 * k, 0.3);
  }
  EXPECT_TRUE(r.summary.image_sequence);
}

TEST(ClipTest, BadSequencesNameTheFileAndWhatIsMissing) {
  const fs::path dir = TempDir("clip_bad");
  WriteSequence(dir / "a", "img", 3);
  ClipSource none((dir / "a" / "nothing%03d.png").string());
  none.frame_interval_s = 0.1;
  EXPECT_NE(Message([&] { ProbeClip(none); }).find("no image matches the pattern"),
            std::string::npos);
  ClipSource no_interval((dir / "a" / "img%03d.png").string());
  const std::string m = Message([&] { ProbeClip(no_interval); });
  EXPECT_NE(m.find("--fps"), std::string::npos) << m;
  ClipSource bad_pattern((dir / "a" / "img%s.png").string());
  EXPECT_NE(Message([&] { ProbeClip(bad_pattern); }).find("not an image pattern"),
            std::string::npos);
  WriteSequence(dir / "a", "other", 2);
  ClipSource two((dir / "a").string());
  two.frame_interval_s = 0.1;
  EXPECT_NE(Message([&] { ProbeClip(two); }).find("2 image sequences"), std::string::npos);
  WriteFile(dir / "broken000.jpg", "not an image");
  ClipSource broken((dir / "broken000.jpg").string());
  broken.frame_interval_s = 0.1;
  EXPECT_NE(Message([&] { ProbeClip(broken); }).find("cannot decode the image"), std::string::npos);
}

// A zip of `files` (name -> bytes).
void WriteZip(const fs::path& path, const std::map<std::string, std::string>& files) {
  int error = 0;
  zip_t* z = zip_open(path.string().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  ASSERT_NE(z, nullptr);
  for (const auto& [name, bytes] : files) {
    void* copy = std::malloc(bytes.size());
    std::memcpy(copy, bytes.data(), bytes.size());
    zip_source_t* src = zip_source_buffer(z, copy, bytes.size(), 1);
    ASSERT_GE(zip_file_add(z, name.c_str(), src, ZIP_FL_OVERWRITE), 0);
  }
  ASSERT_EQ(zip_close(z), 0);
}

std::string Project(const std::string& video) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<object class=\"org.opensourcephysics.cabrillo.tracker.TrackerPanel\">\n"
         "  <property name=\"videoclip\" type=\"object\">\n"
         "  <object class=\"org.opensourcephysics.media.core.VideoClip\">\n"
         "    <property name=\"video\" type=\"object\">\n"
         "    <object class=\"org.opensourcephysics.media.core.ImageVideo\">\n"
         "      <property name=\"path\" type=\"string\">" +
         video +
         "</property>\n"
         "      <property name=\"delta_t\" type=\"double\">50.0</property>\n"
         "    </object>\n"
         "    </property>\n"
         "  </object>\n"
         "  </property>\n"
         "  <property name=\"clipcontrol\" type=\"object\">\n"
         "  <object class=\"org.opensourcephysics.media.core.StepperClipControl\">\n"
         "    <property name=\"delta_t\" type=\"double\">50.0</property>\n"
         "  </object>\n"
         "  </property>\n"
         "  <property name=\"coords\" type=\"object\">\n"
         "  <object class=\"org.opensourcephysics.media.core.ImageCoordSystem\">\n"
         "    <property name=\"framedata\" type=\"array\">\n"
         "      <property name=\"[0]\" type=\"object\">\n"
         "      <object class=\"org.opensourcephysics.media.core.ImageCoordSystem$FrameData\">\n"
         "        <property name=\"xorigin\" type=\"double\">80.0</property>\n"
         "        <property name=\"yorigin\" type=\"double\">60.0</property>\n"
         "        <property name=\"angle\" type=\"double\">0.0</property>\n"
         "        <property name=\"xscale\" type=\"double\">100.0</property>\n"
         "        <property name=\"yscale\" type=\"double\">100.0</property>\n"
         "      </object>\n"
         "      </property>\n"
         "    </property>\n"
         "  </object>\n"
         "  </property>\n"
         "  <property name=\"length_unit\" type=\"string\">m</property>\n"
         "</object>\n";
}

std::map<std::string, std::string> Bundle(int frames) {
  std::map<std::string, std::string> files;
  files["clip.trk"] = Project("videos/clip00.png");
  for (int k = 0; k < frames; ++k) {
    const std::vector<uchar> bytes = Jpeg(k);
    char name[64];
    std::snprintf(name, sizeof name, "videos/clip%02d.png", k);
    files[name] = std::string(bytes.begin(), bytes.end());
  }
  return files;
}

TEST(TrzTest, BundleOpensWithItsProjectAndImages) {
  const fs::path dir = TempDir("trz_ok");
  WriteZip(dir / "clip.trz", Bundle(8));
  const TrzBundle b = OpenTrz((dir / "clip.trz").string());
  EXPECT_EQ(b.trk_entry, "clip.trk");
  EXPECT_EQ(b.clip.path, "videos/clip00.png");
  EXPECT_NEAR(b.clip.frame_interval_s, 0.05, 1e-12);
  const ClipInfo info = ProbeClip(b.clip);
  EXPECT_EQ(info.frames, 8);
  // The command: no --trk, no --camera; the bundle brings both.
  const fs::path vehicles = dir / "v.yaml";
  WriteFile(vehicles, "vehicles:\n  - {name: red, marker: {color: red}}\n");
  const auto r = RunCrashlab("track " + (dir / "clip.trz").string() + " --vehicles " +
                             vehicles.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("frame index x 50.000 ms"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "tracks.csv"));
}

TEST(TrzTest, BadBundlesNameTheArchiveAndEntry) {
  const fs::path dir = TempDir("trz_bad");
  WriteFile(dir / "text.trz", "this is not a zip archive");
  EXPECT_NE(Message([&] { OpenTrz((dir / "text.trz").string()); }).find("not a Tracker bundle"),
            std::string::npos);
  WriteZip(dir / "empty.trz", {{"readme.txt", "hello"}});
  EXPECT_NE(Message([&] { OpenTrz((dir / "empty.trz").string()); }).find("no Tracker project"),
            std::string::npos);
  auto missing = Bundle(2);
  missing["clip.trk"] = Project("videos/elsewhere.mp4");
  WriteZip(dir / "missing.trz", missing);
  const std::string m = Message([&] { OpenTrz((dir / "missing.trz").string()); });
  EXPECT_NE(m.find("missing.trz:clip.trk"), std::string::npos) << m;
  EXPECT_NE(m.find("does not hold"), std::string::npos) << m;
  auto escape = Bundle(2);
  escape["clip.trk"] = Project("../../etc/passwd.png");
  WriteZip(dir / "escape.trz", escape);
  EXPECT_NE(Message([&] { OpenTrz((dir / "escape.trz").string()); }).find("outside"),
            std::string::npos);
  // Nothing is written when the bundle is bad.
  const fs::path vehicles = dir / "v.yaml";
  WriteFile(vehicles, "vehicles:\n  - {name: red, marker: {color: red}}\n");
  const auto r = RunCrashlab("track " + (dir / "missing.trz").string() + " --vehicles " +
                             vehicles.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(TrzTest, InitOutsideTheFrameIsRefused) {
  const fs::path dir = TempDir("trz_init");
  WriteZip(dir / "clip.trz", Bundle(3));
  const fs::path vehicles = dir / "v.yaml";
  WriteFile(vehicles,
            "vehicles:\n  - {name: a, marker: {color: red}}\n  - {name: b, marker: {color: "
            "red}}\n");
  const auto r =
      RunCrashlab("track " + (dir / "clip.trz").string() + " --vehicles " + vehicles.string() +
                  " --init a:500,10 --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--init"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("outside the 160x120 frame"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// The real bundle: two same-green pucks, an arm in the frame. With defaults
// (the bundle's own calibration): appearance mode, both pucks in every frame,
// no swap, each within the limit bench/real_footage holds it to (RealFootage:
// hypot(1.5 px, the marks' own scatter), 1.86 px for the striker "mass A" and
// 1.53 px for the tethered "mass B"; docs/tracking.md), merged frames
// included here.
TEST(TrzTest, RealTetheredPucksKeepTheirIdentity) {
  const fs::path trz = testing::kRealDir / "collision_tethered" / "collision_tethered.trz";
  const fs::path dir = TempDir("trz_real");
  pipeline::TrackOptions o;
  o.video = trz.string();
  o.vehicles = "datasets/vehicles/tethered-pucks.yaml";
  o.out = (dir / "out").string();
  const pipeline::TrackOutput out = pipeline::Track(o, {});
  EXPECT_EQ(out.mode, "appearance");
  // The provenance beside the tracks says how the frames were timed.
  const std::string provenance = e2e::ReadFile(dir / "out" / "tracks.json");
  EXPECT_NE(provenance.find("\"time_source\": \"frame index x 66.000 ms"), std::string::npos)
      << provenance;
  EXPECT_NE(provenance.find("\"mode\": \"appearance\""), std::string::npos) << provenance;
  const TrzBundle b = OpenTrz(trz.string());
  for (std::size_t k = 0; k < out.names.size(); ++k) {
    const TrkTrack* track = b.project.FindTrack(out.names[k]);
    ASSERT_NE(track, nullptr);
    double ss = 0;
    int n = 0;
    for (const TrkPoint& p : track->points) {
      const Point2 mark{p.x_px - kTrackerPixelOffsetPx, p.y_px - kTrackerPixelOffsetPx};
      const Detection* mine = nullptr;
      const Detection* other = nullptr;
      for (const Detection& d : out.result.points) {
        if (d.frame != p.frame || !d.found()) continue;
        (d.vehicle == static_cast<int>(k) ? mine : other) = &d;
      }
      ASSERT_NE(mine, nullptr) << out.names[k] << " frame " << p.frame;
      const double e = std::hypot(mine->u_px - mark.x, mine->v_px - mark.y);
      if (other) {
        EXPECT_LT(e, std::hypot(other->u_px - mark.x, other->v_px - mark.y));
      }
      ss += e * e;
      ++n;
    }
    const double rmse = std::sqrt(ss / n);
    std::printf("[ tethered ] %s: RMSE %.2f px over %d hand marks\n", out.names[k].c_str(), rmse,
                n);
    EXPECT_LT(rmse, out.names[k] == "mass A" ? 1.86 : 1.53) << out.names[k];
  }
}

}  // namespace
}  // namespace crashlab::video

namespace crashlab::video {
namespace {

// The names of an object's properties, in order.
std::vector<std::string> PropertyNames(const std::string& xml, std::size_t object_at) {
  std::vector<std::string> names;
  const std::size_t end = xml.find("name=\"framedata\"", object_at);
  for (std::size_t p = xml.find("<property name=\"", object_at); p < end;
       p = xml.find("<property name=\"", p + 1)) {
    const std::size_t q = xml.find('"', p + 16);
    const std::string name = xml.substr(p + 16, q - p - 16);
    if (name != "red" && name != "green" && name != "blue" && name != "alpha" && name != "mass")
      names.push_back(name);
  }
  return names;
}

// track --trk-out: the project read back by crashlab's own reader holds the
// tracks as they were tracked (to the file's 0.01 px), the hand marks as they
// were, and the added tracks have the layout of the project's own.
TEST(TrkOutTest, TracksReadBackBesideTheHandMarks) {
  const fs::path dir = TempDir("trk_out");
  pipeline::TrackOptions o;
  o.video = testing::kPucksVideo.string();
  o.trk = testing::kPucksTrk.string();
  o.trk_unit = "cm";
  o.vehicles = "datasets/vehicles/pucks.yaml";
  o.out = (dir / "out").string();
  o.trk_out = true;
  const pipeline::TrackOutput out = pipeline::Track(o, {});
  const fs::path written = dir / "out" / "tracks.trk";
  ASSERT_TRUE(fs::exists(written));
  TrkOptions unit;
  unit.length_unit = "cm";
  const TrkProject original = LoadTrk(o.trk, unit);
  const TrkProject back = LoadTrk(written.string(), unit);
  EXPECT_EQ(back.video_path, fs::weakly_canonical(o.video).string());
  for (const TrkTrack& t : original.tracks) {
    const TrkTrack* same = back.FindTrack(t.name);
    ASSERT_NE(same, nullptr) << t.name;
    ASSERT_EQ(same->points.size(), t.points.size());
    for (std::size_t i = 0; i < t.points.size(); ++i) {
      EXPECT_EQ(same->points[i].frame, t.points[i].frame);
      EXPECT_DOUBLE_EQ(same->points[i].x_px, t.points[i].x_px);
    }
  }
  for (std::size_t k = 0; k < out.names.size(); ++k) {
    const TrkTrack* mine = back.FindTrack("crashlab " + out.names[k]);
    ASSERT_NE(mine, nullptr) << out.names[k];
    std::size_t i = 0;
    for (const Detection& d : out.result.points) {
      if (d.vehicle != static_cast<int>(k) || !d.found()) continue;
      ASSERT_LT(i, mine->points.size());
      EXPECT_EQ(mine->points[i].frame, d.frame);
      EXPECT_NEAR(mine->points[i].x_px - kTrackerPixelOffsetPx, d.u_px, 0.006);
      EXPECT_NEAR(mine->points[i].y_px - kTrackerPixelOffsetPx, d.v_px, 0.006);
      ++i;
    }
    EXPECT_EQ(i, mine->points.size());
  }
  // The layout: the added point mass has the properties of the project's
  // own (the colour's parts and the mass aside), in the same order.
  const std::string text = e2e::ReadFile(written);
  const std::string kPointMass = "cabrillo.tracker.PointMass\">";
  const std::size_t theirs = text.find(kPointMass);
  const std::size_t ours = text.find(kPointMass, text.find("crashlab blue") - 200);
  ASSERT_NE(theirs, std::string::npos);
  EXPECT_EQ(PropertyNames(text, theirs), PropertyNames(text, ours));
}

// A header declaring an absurd size is refused before decoding; a JPEG
// whose scan is damaged is refused, its intact original passes.
TEST(ImageCheck, HeadersAndDamagedJpegs) {
  cv::Mat image(120, 160, CV_8UC3, cv::Scalar(40, 90, 200));
  cv::circle(image, {80, 60}, 30, cv::Scalar(250, 250, 250), -1);
  std::vector<unsigned char> png, jpeg;
  cv::imencode(".png", image, png);
  cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
  const std::string png_bytes(png.begin(), png.end()), jpeg_bytes(jpeg.begin(), jpeg.end());
  EXPECT_NO_THROW(CheckImageHeader(png_bytes, "a.png"));
  EXPECT_NO_THROW(CheckImageHeader(jpeg_bytes, "a.jpg"));
  EXPECT_NO_THROW(CheckJpegIntact(jpeg_bytes, "a.jpg"));
  EXPECT_NO_THROW(CheckJpegIntact(png_bytes, "a.png"));  // not a JPEG: the decoder judges
  std::string huge = png_bytes;
  for (const int at : {16, 20}) {  // IHDR width and height: 100000 (0x000186a0)
    huge[at] = 0, huge[at + 1] = 0x01, huge[at + 2] = static_cast<char>(0x86),
    huge[at + 3] = static_cast<char>(0xa0);
  }
  try {
    CheckImageHeader(huge, "huge.png");
    ADD_FAILURE() << "a 100000 x 100000 header passed";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "huge.png");
    EXPECT_NE(e.message().find("100000 x 100000"), std::string::npos) << e.what();
  }
  std::string cut = jpeg_bytes.substr(0, jpeg_bytes.size() / 2);
  EXPECT_THROW(CheckJpegIntact(cut, "cut.jpg"), core::InputError);
  std::string damaged = jpeg_bytes;
  for (std::size_t i = damaged.size() / 2; i < damaged.size() / 2 + 200; ++i) damaged[i] = '\xff';
  EXPECT_THROW(CheckJpegIntact(damaged, "damaged.jpg"), core::InputError);
}

}  // namespace
}  // namespace crashlab::video

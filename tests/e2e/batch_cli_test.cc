// crashlab batch and merge, end to end: a folder of scenarios and a list of
// real clips, a failed input's row, the same bytes for any --jobs, a resumed
// batch reusing what it finished, shards merged into the one-machine bytes,
// and bad input refused with nothing written. Small inputs: the whole file
// runs in a few seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "core/csv.h"
#include "core/error.h"
#include "e2e_util.h"
#include "pipeline/batch.h"
#include "pipeline/shard.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

// Every file under `dir`, by its path relative to it, with its bytes.
std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = ReadFile(e.path());
  }
  return files;
}

// Three bundled scenarios and one that is not YAML.
fs::path ScenarioFolder() {
  const fs::path dir = TempDir("scenarios");
  for (const char* s : {"t-bone", "head-on", "rear-end"}) {
    fs::copy_file(fs::path("datasets/scenarios") / (std::string(s) + ".yaml"),
                  dir / (std::string(s) + ".yaml"));
  }
  WriteFile(dir / "broken.yaml", "vehicles: [oops\n");
  return dir;
}

// The rows of batch.csv by input.
std::map<std::string, std::map<std::string, std::string>> Rows(const fs::path& csv) {
  core::CsvReadOptions read;
  read.unguard_formulas = true;
  const auto rows = core::ParseCsv(ReadFile(csv), csv.string(), read);
  std::map<std::string, std::map<std::string, std::string>> out;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    auto& row = out[rows[r].fields[0]];
    for (std::size_t c = 0; c < rows[0].fields.size(); ++c) {
      row[rows[0].fields[c]] = rows[r].fields[c];
    }
  }
  return out;
}

TEST(ShardTest, ParsesAndSplitsEveryInputOnce) {
  EXPECT_EQ(pipeline::ParseShard("3/4").index, 3);
  EXPECT_EQ(pipeline::ParseShard("3/4").count, 4);
  for (const char* bad : {"3/2", "0/2", "1/0", "2", "a/b", "1/2/3", "-1/2", ""}) {
    EXPECT_THROW(pipeline::ParseShard(bad), core::InputError) << bad;
  }
  for (int n = 1; n <= 5; ++n) {
    for (std::size_t i = 0; i < 23; ++i) {
      int holders = 0;
      for (int k = 1; k <= n; ++k) holders += pipeline::Shard{k, n}.Holds(i);
      EXPECT_EQ(holders, 1) << i << " of " << n;
    }
  }
}

TEST(BatchOptionsTest, DefaultsWithInputAndOutPass) {
  pipeline::BatchOptions o;
  o.input = "datasets/scenarios";
  o.out = "out/batch";
  EXPECT_NO_THROW(o.Check());
}

TEST(BatchCliTest, ScenariosSimulatedFailedRowAndSameBytesForAnyJobs) {
  const fs::path in = ScenarioFolder(), tmp = TempDir("out");
  const RunResult one =
      RunCrashlab("batch " + in.string() + " --simulate --jobs 1 --out " + (tmp / "j1").string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_NE(one.output.find("4 input(s) here of 4: 4 ran, 0 reused"), std::string::npos)
      << one.output;
  const RunResult two =
      RunCrashlab("batch " + in.string() + " --simulate -j 2 -q --out " + (tmp / "j2").string());
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_EQ(Tree(tmp / "j1"), Tree(tmp / "j2"));

  auto rows = Rows(tmp / "j1" / "batch.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows["broken"]["status"], "failed");
  EXPECT_EQ(rows["broken"]["exit_code"], "2");
  EXPECT_NE(rows["broken"]["message"].find("broken.yaml:2"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp / "j1" / "broken"));
  // The T-bone's collision as the simulator has it: equal and opposite
  // impulses, so the lighter-or-equal robots' delta-v agree.
  EXPECT_EQ(rows["t-bone"]["status"], "ok");
  EXPECT_NEAR(std::stod(rows["t-bone"]["delta_v_1_mps"]), 0.2375, 0.002);
  EXPECT_NEAR(std::stod(rows["t-bone"]["speed_before_1_mps"]), 0.417, 0.002);
  EXPECT_TRUE(fs::exists(tmp / "j1" / "t-bone" / "events.json"));
  EXPECT_NE(ReadFile(tmp / "j1" / "report.html").find("broken (exit 2)"), std::string::npos);
}

TEST(BatchCliTest, ResumesReusingFinishedInputsAndRunsChangedOnes) {
  const fs::path in = ScenarioFolder(), out = TempDir("out") / "b";
  ASSERT_EQ(RunCrashlab("batch " + in.string() + " --simulate -q --out " + out.string()).exit_code,
            0);
  const auto before = Tree(out);
  const RunResult again = RunCrashlab("batch " + in.string() + " --simulate --out " + out.string());
  ASSERT_EQ(again.exit_code, 0) << again.output;
  // The three finished are reused; the failed one runs again (and fails again).
  EXPECT_NE(again.output.find("1 ran, 3 reused"), std::string::npos) << again.output;
  EXPECT_EQ(Tree(out), before);
  // A fixed input runs; the others stay reused.
  fs::copy_file("datasets/scenarios/glancing.yaml", in / "broken.yaml",
                fs::copy_options::overwrite_existing);
  const RunResult fixed = RunCrashlab("batch " + in.string() + " --simulate --out " + out.string());
  EXPECT_NE(fixed.output.find("1 ran, 3 reused (finished before), 0 failed"), std::string::npos)
      << fixed.output;
  EXPECT_TRUE(fs::exists(out / "broken" / "batch_input.json"));
}

TEST(BatchCliTest, ShardsMergeIntoTheOneMachineBytes) {
  const fs::path in = ScenarioFolder(), tmp = TempDir("out");
  ASSERT_EQ(RunCrashlab("batch " + in.string() + " --simulate -q --out " + (tmp / "one").string())
                .exit_code,
            0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const fs::path s = tmp / ("shard" + std::to_string(k));
    ASSERT_EQ(RunCrashlab("batch " + in.string() + " --simulate -q --shard " + std::to_string(k) +
                          "/3 --out " + s.string())
                  .exit_code,
              0);
    shards = s.string() + " " + shards;  // any order
  }
  const RunResult merged = RunCrashlab("merge " + shards + "--out " + (tmp / "merged").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(Tree(tmp / "merged"), Tree(tmp / "one"));
  EXPECT_EQ(Tree(tmp / "merged").size(), 3u + 3u * 4u);
}

TEST(BatchCliTest, BadInputExitsTwoNamingTheFlagOrFolderAndWritesNothing) {
  const fs::path in = ScenarioFolder(), tmp = TempDir("out");
  const RunResult shard =
      RunCrashlab("batch " + in.string() + " --simulate --shard 3/2 --out " + (tmp / "x").string());
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.output.find("--shard"), std::string::npos) << shard.output;
  EXPECT_FALSE(fs::exists(tmp / "x"));

  // Shards of two different batches (one folder has a scenario more).
  ASSERT_EQ(RunCrashlab("batch " + in.string() + " --simulate -q --shard 1/2 --out " +
                        (tmp / "a1").string())
                .exit_code,
            0);
  fs::copy_file("datasets/scenarios/glancing.yaml", in / "glancing.yaml");
  ASSERT_EQ(RunCrashlab("batch " + in.string() + " --simulate -q --shard 2/2 --out " +
                        (tmp / "b2").string())
                .exit_code,
            0);
  const RunResult other = RunCrashlab("merge " + (tmp / "a1").string() + " " +
                                      (tmp / "b2").string() + " --out " + (tmp / "m").string());
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.output.find((tmp / "b2").string() + ": a shard of another run"),
            std::string::npos)
      << other.output;
  const RunResult missing =
      RunCrashlab("merge " + (tmp / "a1").string() + " --out " + (tmp / "m").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("shard(s) 2/2 missing"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(tmp / "m"));

  const fs::path list = tmp / "list.csv";
  WriteFile(list, "clip,colour\na.mp4,red\n");
  const RunResult column = RunCrashlab("batch " + list.string() + " --out " + (tmp / "l").string());
  EXPECT_EQ(column.exit_code, 2);
  EXPECT_NE(column.output.find(list.string() + ":1: colour: unknown column"), std::string::npos)
      << column.output;
  WriteFile(list, "clip\na.mp4\n");
  const RunResult vehicles =
      RunCrashlab("batch " + list.string() + " --out " + (tmp / "l").string());
  EXPECT_EQ(vehicles.exit_code, 2);
  EXPECT_NE(vehicles.output.find(list.string() + ":2: --vehicles"), std::string::npos)
      << vehicles.output;
  EXPECT_FALSE(fs::exists(tmp / "l"));
}

// Two real clips and a corrupt one from a list, through tracking and the
// fit: the corrupt clip's row fails, the others' folders are what
// `crashlab reconstruct` writes.
TEST(BatchCliTest, ClipsFromAListWithACorruptOne) {
  const fs::path tmp = TempDir("clips");
  const fs::path real = fs::absolute("datasets/real"), vehicles = fs::absolute("datasets/vehicles");
  WriteFile(tmp / "bad.mp4", "not a video at all\n");
  WriteFile(tmp / "list.csv",
            "id,clip,vehicles,trk,trk_unit\n"
            "pucks," +
                (real / "pucks_collide/videos/PucksCollide.mp4").string() + "," +
                (vehicles / "pucks.yaml").string() + "," +
                (real / "pucks_collide/PucksCollide.trk").string() +
                ",cm\n"
                "carts," +
                (real / "two_carts/videos/two-carts_two-carts.mp4").string() + "," +
                (vehicles / "carts.yaml").string() + "," +
                (real / "two_carts/two-carts_two-carts.trk").string() +
                ",\n"
                "corrupt,bad.mp4," +
                (vehicles / "pucks.yaml").string() + "," +
                (real / "pucks_collide/PucksCollide.trk").string() + ",cm\n");
  const std::string list = (tmp / "list.csv").string();
  const RunResult r = RunCrashlab("batch " + list + " -j 2 --out " + (tmp / "a").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(RunCrashlab("batch " + list + " -j 1 -q --out " + (tmp / "b").string()).exit_code, 0);
  EXPECT_EQ(Tree(tmp / "a"), Tree(tmp / "b"));
  auto rows = Rows(tmp / "a" / "batch.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows["corrupt"]["status"], "failed");
  EXPECT_EQ(rows["corrupt"]["exit_code"], "2");
  EXPECT_NE(rows["corrupt"]["message"].find("bad.mp4"), std::string::npos);
  EXPECT_EQ(rows["corrupt"]["source"], list + ":4");
  EXPECT_EQ(rows["pucks"]["status"], "ok");
  EXPECT_EQ(rows["pucks"]["verdict_momentum"], "conserved");
  // The clip's folder holds what `crashlab reconstruct` writes, byte for byte.
  const RunResult alone = RunCrashlab(
      "reconstruct " + (real / "pucks_collide/videos/PucksCollide.mp4").string() + " --trk " +
      (real / "pucks_collide/PucksCollide.trk").string() + " --trk-unit cm --vehicles " +
      (vehicles / "pucks.yaml").string() + " -q --out " + (tmp / "alone").string());
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  for (const char* f : {"reconstruction.json", "tracks.csv", "tracks.json", "motion.csv"}) {
    EXPECT_EQ(ReadFile(tmp / "a" / "pucks" / f), ReadFile(tmp / "alone" / f)) << f;
  }
  EXPECT_EQ(rows["carts"]["impact_from"], "");  // they never collide
  EXPECT_TRUE(fs::exists(tmp / "a" / "pucks" / "reconstruction.json"));
  EXPECT_FALSE(fs::exists(tmp / "a" / "corrupt"));
}

// The T-bone's restitution, red's start speed and blue's PWM drawn: the same
// bytes for any --jobs and for 3 shards merged; the restitution the
// simulator measures follows the drawn one; an unknown field is refused.
TEST(SweepCliTest, DrawsMergeIntoTheOneMachineBytesAndFollowTheDrawnValues) {
  const fs::path tmp = TempDir("sweep");
  const std::string sweep =
      "sweep datasets/scenarios/t-bone.yaml --vary collision.restitution=0.1:0.6 "
      "--vary vehicles.red.start.speed_mps=0.3:0.5 --vary vehicles[1].pwm=150:230 --draws 24 "
      "--seed 5 -q ";
  ASSERT_EQ(RunCrashlab(sweep + "-j 1 --out " + (tmp / "j1").string()).exit_code, 0);
  ASSERT_EQ(RunCrashlab(sweep + "-j 2 --out " + (tmp / "j2").string()).exit_code, 0);
  EXPECT_EQ(Tree(tmp / "j1"), Tree(tmp / "j2"));
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const fs::path s = tmp / ("s" + std::to_string(k));
    ASSERT_EQ(
        RunCrashlab(sweep + "--shard " + std::to_string(k) + "/3 --out " + s.string()).exit_code,
        0);
    shards += s.string() + " ";
  }
  const RunResult merged = RunCrashlab("merge " + shards + "--out " + (tmp / "m").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(Tree(tmp / "m"), Tree(tmp / "j1"));

  core::CsvReadOptions read;
  const auto rows = core::ParseCsv(ReadFile(tmp / "j1" / "sweep.csv"), "sweep.csv", read);
  ASSERT_EQ(rows.size(), 25u);
  const auto& h = rows[0].fields;
  const auto col = [&](const char* n) { return std::find(h.begin(), h.end(), n) - h.begin(); };
  std::set<std::string> pwms;
  int collided = 0;
  std::vector<double> drawn_e, measured_e;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r].fields;
    EXPECT_EQ(f[col("draw")], std::to_string(r - 1));
    ASSERT_EQ(f[col("status")], "ok") << f[col("message")];
    const double drawn = std::stod(f[col("collision.restitution")]);
    EXPECT_GE(drawn, 0.1);
    EXPECT_LE(drawn, 0.6);
    const std::string pwm = f[col("vehicles[1].pwm")];
    EXPECT_EQ(pwm.find('.'), std::string::npos) << pwm;  // an integer field drawn as one
    pwms.insert(pwm);
    // A slow blue robot misses red: no collision, no outcome.
    if (f[col("collided")] != "yes") {
      EXPECT_EQ(f[col("delta_v_1_mps")], "");
      continue;
    }
    ++collided;
    drawn_e.push_back(drawn);
    measured_e.push_back(std::stod(f[col("restitution")]));
  }
  // The restitution measured at the contact point follows the drawn one
  // (glancing contacts of a slow robot move it by up to 0.2; T-bones by 0.05).
  ASSERT_GE(collided, 12);
  double ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < drawn_e.size(); ++i) ma += drawn_e[i], mb += measured_e[i];
  ma /= drawn_e.size();
  mb /= drawn_e.size();
  for (std::size_t i = 0; i < drawn_e.size(); ++i) {
    sab += (drawn_e[i] - ma) * (measured_e[i] - mb);
    saa += (drawn_e[i] - ma) * (drawn_e[i] - ma);
    sbb += (measured_e[i] - mb) * (measured_e[i] - mb);
  }
  EXPECT_GT(sab / std::sqrt(saa * sbb), 0.8);
  EXPECT_GT(pwms.size(), 10u);
  EXPECT_NE(ReadFile(tmp / "j1" / "report.html").find("against collision.restitution"),
            std::string::npos);

  const RunResult unknown = RunCrashlab(
      "sweep datasets/scenarios/t-bone.yaml --vary vehicles.red.start.sped_mps=0.3:0.5 --out " +
      (tmp / "bad").string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("--vary: unknown field 'vehicles.red.start.sped_mps'"),
            std::string::npos)
      << unknown.output;
  const RunResult range = RunCrashlab(
      "sweep datasets/scenarios/t-bone.yaml --vary collision.restitution=0.1:1.5 --out " +
      (tmp / "bad").string());
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_NE(range.output.find("the value 1.5 is refused"), std::string::npos) << range.output;
  EXPECT_FALSE(fs::exists(tmp / "bad"));
}

}  // namespace
}  // namespace crashlab::e2e

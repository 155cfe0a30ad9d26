// No number a person reads is printed with more digits than it supports
// (#25): every kind of folder crashlab writes (demo, simulate, reconstruct,
// track, fit, identify, experiment, homework make, homework check), made by
// the README's and the docs' own commands, its page and what the command
// printed are read for
//  - "value ± sigma" (or "+-") whose value has more decimal places than its
//    sigma, or whose sigma has more than two significant figures;
//  - a number with an exponent ("6.742e-05", "1.2e+05");
//  - a number with a decimal point and seven or more significant figures
//    ("9.258760534", "0.6000000000000001"): floating-point noise.
// Inside a page only the text counts (tags and attributes are stripped;
// tooltips, <title>, are text), and the figures' own coordinates are not
// read. The checker is itself tested on text made to break each rule.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "e2e_util.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

// A page's text: its tags stripped (the text of <title> and <text> kept,
// <style> dropped), the few character references it uses decoded.
std::string PageText(const std::string& html) {
  std::string text;
  for (std::size_t i = 0; i < html.size();) {
    if (html.compare(i, 6, "<style") == 0) {
      const std::size_t end = html.find("</style>", i);
      i = end == std::string::npos ? html.size() : end + 8;
      text += ' ';
    } else if (html[i] == '<') {
      const std::size_t end = html.find('>', i);
      i = end == std::string::npos ? html.size() : end + 1;
      text += ' ';
    } else {
      text += html[i++];
    }
  }
  for (const auto& [from, to] :
       std::vector<std::pair<std::string, std::string>>{{"&plusmn;", "\xC2\xB1"},
                                                        {"&#177;", "\xC2\xB1"},
                                                        {"&lt;", "<"},
                                                        {"&gt;", ">"},
                                                        {"&#39;", "'"},
                                                        {"&quot;", "\""},
                                                        {"&amp;", "&"}}) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
      text.replace(at, from.size(), to);
      at += to.size();
    }
  }
  return text;
}

std::size_t Decimals(const std::string& number) {
  const std::size_t dot = number.find('.');
  const std::size_t end = number.find_first_of("eE");
  return dot == std::string::npos ? 0 : (end == std::string::npos ? number.size() : end) - dot - 1;
}

std::size_t Significant(const std::string& number) {
  std::string digits;
  for (char c : number) {
    if (c == 'e' || c == 'E') break;
    if (c >= '0' && c <= '9') digits += c;
  }
  const std::size_t first = digits.find_first_not_of('0');
  return first == std::string::npos ? 1 : digits.size() - first;
}

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsWordChar(char c) {
  return IsDigit(c) || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}

// A number starting at `at` ("-0.25", "3", "6.7e-05"), standing alone: not
// part of a word, a version, a path or a time of day; its length, or 0.
std::size_t NumberAt(const std::string& t, std::size_t at) {
  if (at > 0) {
    const char b = t[at - 1];
    if (IsWordChar(b) || b == '.' || b == '#' || b == '/' || b == ':' || (b == '-' && t[at] != '-'))
      return 0;
  }
  std::size_t i = at;
  if (i < t.size() && t[i] == '-') ++i;
  const std::size_t digits = i;
  while (i < t.size() && IsDigit(t[i])) ++i;
  if (i == digits) return 0;
  if (i + 1 < t.size() && t[i] == '.' && IsDigit(t[i + 1])) {
    ++i;
    while (i < t.size() && IsDigit(t[i])) ++i;
  }
  if (i + 1 < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    std::size_t k = i + 1;
    if (k < t.size() && (t[k] == '-' || t[k] == '+')) ++k;
    if (k < t.size() && IsDigit(t[k])) {
      while (k < t.size() && IsDigit(t[k])) ++k;
      i = k;
    }
  }
  if (i < t.size() && (IsWordChar(t[i]) || (t[i] == '.' && i + 1 < t.size() && IsDigit(t[i + 1]))))
    return 0;
  return i - at;
}

// What in `text` breaks the rules above, each with some context.
std::vector<std::string> DigitsBeyondSupport(const std::string& text) {
  std::vector<std::string> found;
  const auto context = [&](std::size_t at, std::size_t length) {
    const std::size_t from = at > 40 ? at - 40 : 0;
    std::string c = text.substr(from, length + (at - from) + 20);
    for (char& ch : c) {
      if (ch == '\n') ch = ' ';
    }
    return c;
  };
  for (std::size_t at = 0; at < text.size(); ++at) {
    const std::size_t length = NumberAt(text, at);
    if (length == 0) continue;
    const std::string n = text.substr(at, length);
    const bool exponent = n.find_first_of("eE") != std::string::npos;
    if (exponent || (n.find('.') != std::string::npos && Significant(n) >= 7)) {
      found.push_back((exponent ? "exponent: " : "noise: ") + context(at, length));
    }
    // "value ± sigma", "value +- sigma".
    std::size_t k = at + length;
    if (k < text.size() && text[k] == ' ') ++k;
    std::size_t sign = 0;
    if (text.compare(k, 2, "\xC2\xB1") == 0 || text.compare(k, 2, "+-") == 0) sign = 2;
    if (sign > 0) {
      k += sign;
      if (k < text.size() && text[k] == ' ') ++k;
      const std::size_t sigma_length = k < text.size() ? NumberAt(text, k) : 0;
      if (sigma_length > 0) {
        const std::string sigma = text.substr(k, sigma_length);
        if (Decimals(n) > Decimals(sigma) || Significant(sigma) > 2) {
          found.push_back("value +- sigma: " + context(at, k + sigma_length - at));
        }
      }
    }
    at += length - 1;
  }
  return found;
}

TEST(Digits, TheCheckerCatchesEachRule) {
  // Fewer decimals than the sigma's is no claim of precision: allowed.
  EXPECT_TRUE(DigitsBeyondSupport("0.578 \xC2\xB1 0.007, 36.2 +- 0.51 %, 1234 +- 56").empty());
  EXPECT_EQ(DigitsBeyondSupport("v = 0.2418 +- 0.0237 m/s").size(), 1u);  // 3 figures of sigma
  EXPECT_EQ(DigitsBeyondSupport("0.001667 +- 0.00086").size(), 1u);       // a decimal too many
  EXPECT_EQ(DigitsBeyondSupport("[-0.0004772, -6.742e-05]").size(), 1u);  // the exponent
  EXPECT_EQ(DigitsBeyondSupport("9.258760534 m/s at 127.3 deg").size(), 1u);
  EXPECT_EQ(DigitsBeyondSupport("-1.2e+05 J").size(), 1u);
  EXPECT_TRUE(
      DigitsBeyondSupport("frame 1234567, 59,000,000 runs, file-2.0.1.tar, 0.0003346").empty());
  EXPECT_EQ(PageText("<td title=\"x 0.123456789\">1 &plusmn; 2</td><title>6.1e-06</title>"),
            " 1 \xC2\xB1 2  6.1e-06 ");
}

// Each kind of folder, made as the docs make it, in `dir`; the commands'
// output into `printed`.
void MakeEveryKind(const fs::path& dir, std::string& printed) {
  const std::string d = dir.string();
  const std::vector<std::string> commands = {
      "demo --out " + d + "/demo",
      "simulate datasets/scenarios/t-bone.yaml --out " + d + "/simulate",
      "reconstruct datasets/real/pucks_collide/videos/PucksCollide.mp4 --trk "
      "datasets/real/pucks_collide/PucksCollide.trk --trk-unit cm --vehicles "
      "datasets/vehicles/pucks.yaml --out " +
          d + "/reconstruct",
      "reconstruct datasets/real/collision_tethered/collision_tethered.trz --vehicles "
      "datasets/vehicles/tethered-pucks.yaml --out " +
          d + "/tethered",
      "track datasets/real/two_carts/videos/two-carts_two-carts.mp4 --trk "
      "datasets/real/two_carts/two-carts_two-carts.trk --vehicles datasets/vehicles/carts.yaml "
      "--out " +
          d + "/track",
      "fit " + d + "/track/tracks.csv --vehicles datasets/vehicles/carts.yaml --out " + d + "/fit",
      "simulate datasets/scenarios/lamp-robot-teacher.yaml --out " + d + "/lamp",
      "identify " + d +
          "/lamp/trajectory.csv --scenario datasets/scenarios/lamp-robot.yaml --out " + d +
          "/identify",
      "experiment --scenario datasets/scenarios/lamp-robot.yaml --out " + d + "/experiment",
      "homework make datasets/homework/momentum.yaml --roster datasets/homework/roster.csv --out " +
          d + "/homework_make",
      "homework check " + d + "/homework_make/key.json datasets/homework/answers-example.csv " +
          "--out " + d + "/homework_check"};
  for (const std::string& c : commands) {
    const RunResult r = RunCrashlab(c);
    ASSERT_EQ(r.exit_code, 0) << c << "\n" << r.output;
    printed += r.output;
  }
  for (const char* kind :
       {"simulate", "track", "fit", "identify", "homework_make", "homework_check"}) {
    if (fs::exists(dir / kind / "report.html")) continue;
    const RunResult r = RunCrashlab("report " + d + "/" + kind);
    ASSERT_EQ(r.exit_code, 0) << kind << "\n" << r.output;
  }
}

TEST(Digits, NoPageOrSummaryPrintsMoreDigitsThanItsNumbersSupport) {
  const fs::path dir = TempDir("digits");
  std::string printed;
  ASSERT_NO_FATAL_FAILURE(MakeEveryKind(dir, printed));
  std::vector<std::pair<std::string, std::string>> texts = {{"the commands' output", printed}};
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename() == "report.html") {
      texts.push_back({entry.path().string(), PageText(ReadFile(entry.path()))});
    }
  }
  EXPECT_GE(texts.size(), 10u);  // the output and a page of every kind but experiment's
  texts.push_back({"experiment.svg", PageText(ReadFile(dir / "experiment" / "experiment.svg"))});
  for (const auto& [where, text] : texts) {
    for (const std::string& bad : DigitsBeyondSupport(text)) ADD_FAILURE() << where << ": " << bad;
  }
}

}  // namespace
}  // namespace crashlab::e2e

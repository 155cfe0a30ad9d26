// The summary a class reads first, read back from the page: the real puck
// clip's folder (tests/report/data/pucks_collide: crashlab reconstruct of
// datasets/real/pucks_collide) and a simulated T-bone (tests/report/data/
// t-bone: crashlab simulate, trajectory.csv thinned to every tenth row). The
// numbers on the page are checked against the JSON they come from (momentum
// and energy totals, their σ, the verdict words), and no number of the
// summary has more digits than its σ supports.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "report/report.h"

namespace crashlab::report {
namespace {

using Json = nlohmann::json;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

FolderContents Folder(const std::string& dir, const std::vector<std::string>& files) {
  FolderContents c;
  c.folder_name = dir;
  for (const std::string& f : files) c.files[f] = ReadFile("tests/report/data/" + dir + "/" + f);
  return c;
}

FolderContents Pucks() {
  return Folder("pucks_collide",
                {"reconstruction.json", "simulation_fit.json", "tracks.json", "tracks.csv"});
}

// The page's summary: from its heading to the next section's.
std::string SummaryOf(const std::string& html) {
  const std::size_t a = html.find("<h2>Summary</h2>");
  EXPECT_NE(a, std::string::npos);
  if (a == std::string::npos) return "";
  return html.substr(a, html.find("<h2>", a + 4) - a);
}

// The summary's text without tags and without the diagram.
std::string TextOf(const std::string& summary) {
  std::string s = std::regex_replace(summary, std::regex("<svg[\\s\\S]*?</svg>"), " ");
  s = std::regex_replace(s, std::regex("<[^>]*>"), " ");
  return std::regex_replace(s, std::regex("&#39;"), "'");
}

// The table's rows, each cell's text.
std::vector<std::vector<std::string>> RowsOf(const std::string& summary) {
  std::vector<std::vector<std::string>> rows;
  const std::regex tr("<tr>([\\s\\S]*?)</tr>"), td("<td[^>]*>([^<]*)</td>");
  for (auto r = std::sregex_iterator(summary.begin(), summary.end(), tr);
       r != std::sregex_iterator(); ++r) {
    const std::string row = (*r)[1];
    std::vector<std::string> cells;
    for (auto c = std::sregex_iterator(row.begin(), row.end(), td); c != std::sregex_iterator();
         ++c) {
      cells.push_back((*c)[1]);
    }
    if (!cells.empty()) rows.push_back(cells);
  }
  return rows;
}

const std::vector<std::string>& Row(const std::vector<std::vector<std::string>>& rows,
                                    const std::string& body, const std::string& side) {
  for (const auto& r : rows) {
    if (r.size() >= 2 && r[0] == body && r[1] == side) return r;
  }
  static const std::vector<std::string> none;
  ADD_FAILURE() << "no row " << body << " " << side;
  return none;
}

// "0.03773 ± 0.00011" as printed: the numbers and their decimal places.
struct Printed {
  double value = NAN, sigma = NAN;
  int places = 0, sigma_places = 0;
};

int PlacesOf(const std::string& number) {
  const std::size_t dot = number.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(number.size() - dot - 1);
}

Printed Parse(const std::string& cell) {
  Printed p;
  const std::size_t pm = cell.find(" \xC2\xB1 ");
  const std::string v = cell.substr(0, pm);
  p.value = std::stod(v);
  p.places = PlacesOf(v);
  if (pm != std::string::npos) {
    const std::string s = cell.substr(pm + 4);
    p.sigma = std::stod(s);
    p.sigma_places = PlacesOf(s);
  }
  return p;
}

// The printed value is `exact` rounded to its places (one unit of slack
// where the rows were rounded to add up).
void ExpectRounded(double printed, int places, double exact, double units,
                   const std::string& what) {
  EXPECT_LE(std::abs(printed - exact), units * std::pow(10.0, -places) + 1e-12)
      << what << ": printed " << printed << ", from the JSON " << exact;
}

double Units(double v, int places) { return std::round(v * std::pow(10.0, places)); }

// Every "a ± b" of `text` has a σ of two significant figures at most and a
// value to no more places than it; no number is written with an exponent or
// more than six significant figures (3.578e-11, -0.6000000000000001).
void ExpectDigitsSupported(const std::string& text) {
  const std::regex pair("(-?[0-9]+(?:\\.[0-9]+)?) \xC2\xB1 ([0-9]+(?:\\.[0-9]+)?)");
  int pairs = 0;
  for (auto m = std::sregex_iterator(text.begin(), text.end(), pair); m != std::sregex_iterator();
       ++m, ++pairs) {
    const std::string v = (*m)[1], s = (*m)[2];
    std::string digits = std::regex_replace(s, std::regex("\\."), "");
    digits.erase(0, digits.find_first_not_of('0'));
    EXPECT_LE(digits.size(), 2u) << "sigma " << s << " of " << v;
    EXPECT_LE(PlacesOf(v), PlacesOf(s)) << v << " \xC2\xB1 " << s;
  }
  EXPECT_GT(pairs, 5);
  EXPECT_FALSE(std::regex_search(text, std::regex("[0-9][eE][-+]?[0-9]"))) << text;
  const std::regex number("[0-9]+(?:\\.[0-9]+)?");
  for (auto m = std::sregex_iterator(text.begin(), text.end(), number); m != std::sregex_iterator();
       ++m) {
    std::string digits = std::regex_replace(m->str(), std::regex("\\."), "");
    digits.erase(0, digits.find_first_not_of('0'));
    EXPECT_LE(digits.size(), 6u) << m->str();
  }
}

struct Expected {
  double p = 0, p_sigma = 0, ke = 0, ke_sigma = 0;
};

// The totals of one side from the JSON the page reads, computed here again:
// the vector sum of m (vx, vy) with σ from the components', Σ ½ m v² with
// σ² = Σ (m v σ_v)².
Expected WindowTotals(const Json& rec, const char* state) {
  double px = 0, py = 0, sx2 = 0, sy2 = 0;
  Expected e;
  for (const auto& [name, v] : rec["vehicles"].items()) {
    const double m = v["mass_kg"];
    const Json& s = v[state];
    px += m * s["vx_mps"]["value"].get<double>();
    py += m * s["vy_mps"]["value"].get<double>();
    sx2 += std::pow(m * s["vx_mps"]["sigma"].get<double>(), 2);
    sy2 += std::pow(m * s["vy_mps"]["sigma"].get<double>(), 2);
    const double speed = s["speed_mps"]["value"], sigma = s["speed_mps"]["sigma"];
    e.ke += 0.5 * m * speed * speed;
    e.ke_sigma += std::pow(m * speed * sigma, 2);
  }
  e.ke_sigma = std::sqrt(e.ke_sigma);
  e.p = std::hypot(px, py);
  e.p_sigma = std::sqrt(px * px * sx2 + py * py * sy2) / e.p;
  return e;
}

// The table's totals against `expected`, and each side's energies adding up.
void ExpectTotals(const std::vector<std::vector<std::string>>& rows, const std::string& side,
                  const Expected& expected, const std::vector<std::string>& bodies) {
  const std::vector<std::string>& total = Row(rows, "total", side);
  ASSERT_EQ(total.size(), 7u);
  const Printed p = Parse(total[5]), ke = Parse(total[6]);
  ExpectRounded(p.value, p.places, expected.p, 0.5, side + " total momentum");
  ExpectRounded(p.sigma, p.sigma_places, expected.p_sigma, 0.5, side + " its sigma");
  ExpectRounded(ke.value, ke.places, expected.ke, 0.5, side + " total kinetic energy");
  ExpectRounded(ke.sigma, ke.sigma_places, expected.ke_sigma, 0.5, side + " its sigma");
  double sum = 0;
  for (const std::string& b : bodies) {
    const Printed part = Parse(Row(rows, b, side)[6]);
    EXPECT_EQ(part.places, ke.places) << b << " " << side;
    sum += Units(part.value, part.places);
  }
  EXPECT_EQ(sum, Units(ke.value, ke.places)) << side << ": the energies add up as printed";
}

// The pulse's totals (impact.before, after: speed and heading) computed
// again: the components m v (cos h, sin h) with σ from the speed's and the
// heading's, taken as independent.
Expected PulseTotals(const Json& rec, const char* side) {
  double px = 0, py = 0, sx2 = 0, sy2 = 0;
  Expected e;
  for (const auto& [name, b] : rec["impact"][side].items()) {
    const double m = rec["vehicles"][name]["mass_kg"];
    const double v = b["speed_mps"]["value"], sv = b["speed_mps"]["sigma"];
    const double h = b["heading_deg"]["value"].get<double>() * M_PI / 180;
    const double sh = b["heading_deg"]["sigma"].get<double>() * M_PI / 180;
    px += m * v * std::cos(h);
    py += m * v * std::sin(h);
    sx2 += m * m * (std::pow(std::cos(h) * sv, 2) + std::pow(v * std::sin(h) * sh, 2));
    sy2 += m * m * (std::pow(std::sin(h) * sv, 2) + std::pow(v * std::cos(h) * sh, 2));
    e.ke += 0.5 * m * v * v;
    e.ke_sigma += std::pow(m * v * sv, 2);
  }
  e.ke_sigma = std::sqrt(e.ke_sigma);
  e.p = std::hypot(px, py);
  e.p_sigma = std::sqrt(px * px * sx2 + py * py * sy2) / e.p;
  return e;
}

// The sentence: the verdict words and the windows' percentages they rest on.
void ExpectVerdict(const Json& rec, const std::string& text) {
  const Json& window = rec["impact"]["window_average"];
  ASSERT_EQ(rec["impact"]["verdict_momentum"], "conserved");
  ASSERT_EQ(rec["impact"]["verdict_energy"], "inelastic");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      text, m,
      std::regex("momentum is conserved within what this clip can measure: the total changed "
                 "([0-9.]+) \xC2\xB1 ([0-9.]+) %; the collision is inelastic: ([0-9.]+) "
                 "\xC2\xB1 ([0-9.]+) % of the kinetic energy was lost")))
      << text;
  const Json& dp = window["momentum_change_relative"];
  const Json& de = window["energy_lost_relative"];
  ExpectRounded(std::stod(m[1]), PlacesOf(m[1]), 100 * dp["value"].get<double>(), 0.5, "dp %");
  ExpectRounded(std::stod(m[2]), PlacesOf(m[2]), 100 * dp["sigma"].get<double>(), 0.5, "its sigma");
  ExpectRounded(std::stod(m[3]), PlacesOf(m[3]), 100 * de["value"].get<double>(), 0.5, "KE lost %");
  ExpectRounded(std::stod(m[4]), PlacesOf(m[4]), 100 * de["sigma"].get<double>(), 0.5, "its sigma");
}

// Plain words, PDOF named once for the forensic reader; the diagram's arrows.
void ExpectWordsAndDiagram(const std::string& summary, const std::string& text) {
  EXPECT_NE(summary.find("direction of travel"), std::string::npos);
  EXPECT_NE(text.find("The direction of the force on each body"), std::string::npos);
  EXPECT_EQ(std::regex_replace(text, std::regex("PDOF"), "#").size() + 3, text.size());
  EXPECT_NE(summary.find("Momentum: before and after, tail to head"), std::string::npos);
  for (const char* arrow : {"blue before: m v", "red before: m v", "total momentum before",
                            "blue after: m v", "red after: m v", "total momentum after"}) {
    EXPECT_NE(summary.find(arrow), std::string::npos) << arrow;
  }
}

// The real folder as crashlab reconstruct writes it, simulation in the loop:
// the pulse's before and after are the answer, the windows the check.
TEST(Summary, ThePuckClipsPulseIsTheAnswerAndItsWindowsTheCheck) {
  const FolderContents c = Pucks();
  const Json rec = Json::parse(c.files.at("reconstruction.json"));
  ASSERT_TRUE(rec["impact"].contains("before"));
  const std::string summary = SummaryOf(ReportHtml(c));
  const std::string text = TextOf(summary);
  ExpectVerdict(rec, text);
  EXPECT_NE(text.find("the answer below is the fitted simulation's collision pulse"),
            std::string::npos);
  const auto rows = RowsOf(summary);
  ExpectTotals(rows, "before", PulseTotals(rec, "before"), {"blue", "red"});
  ExpectTotals(rows, "after", PulseTotals(rec, "after"), {"blue", "red"});
  // A body's speed as the file gives it, rounded to its σ.
  const Printed speed = Parse(Row(rows, "blue", "before")[3]);
  const Json& blue = rec["impact"]["before"]["blue"]["speed_mps"];
  ExpectRounded(speed.value, speed.places, blue["value"], 0.5, "blue's speed before");
  ExpectRounded(speed.sigma, speed.sigma_places, blue["sigma"], 0.5, "its sigma");
  // The check: the windows' totals, as the file has them.
  const Json& window = rec["impact"]["window_average"];
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      text, m,
      std::regex("The windows give total momentum ([0-9.]+) \xC2\xB1 [0-9.]+ kg m/s at "
                 "[-0-9.]+ \xC2\xB1 [0-9.]+\xC2\xB0 before, [^;]*; total kinetic energy "
                 "([0-9.]+) \xC2\xB1 [0-9.]+ J before")))
      << text;
  ExpectRounded(std::stod(m[1]), PlacesOf(m[1]),
                std::hypot(window["momentum_before_Ns"][0].get<double>(),
                           window["momentum_before_Ns"][1].get<double>()),
                0.5, "the windows' momentum_before_Ns");
  ExpectRounded(std::stod(m[2]), PlacesOf(m[2]), window["kinetic_energy_before_J"], 0.5,
                "the windows' kinetic_energy_before_J");
  // The angular momentum, where the file has it.
  const Json& l = window["angular_momentum"];
  ASSERT_TRUE(std::regex_search(text, m,
                                std::regex("Angular momentum of the pair about [^:]*: ([-0-9.]+) "
                                           "\xC2\xB1 ([0-9.]+) kg m\xC2\xB2/s before")))
      << text;
  ExpectRounded(std::stod(m[1]), PlacesOf(m[1]), l["before"]["value"], 0.5, "L before");
  ExpectRounded(std::stod(m[2]), PlacesOf(m[2]), l["before"]["sigma"], 0.5, "its sigma");
  ExpectWordsAndDiagram(summary, text);
  ExpectDigitsSupported(text);
}

// The same folder without the pulse's before and after and without the
// angular momentum (a reconstruction.json of before they were written, or
// without simulation in the loop): the windows are the answer.
TEST(Summary, WithoutThePulsesSpeedsTheWindowsAreTheAnswer) {
  FolderContents c = Pucks();
  Json rec = Json::parse(c.files.at("reconstruction.json"));
  rec["impact"].erase("before");
  rec["impact"].erase("after");
  rec["impact"]["window_average"].erase("angular_momentum");
  c.files["reconstruction.json"] = rec.dump(2);
  const std::string summary = SummaryOf(ReportHtml(c));
  const std::string text = TextOf(summary);
  ExpectVerdict(rec, text);
  EXPECT_NE(text.find("The numbers below are the kinematic windows'"), std::string::npos);
  const auto rows = RowsOf(summary);
  ExpectTotals(rows, "before", WindowTotals(rec, "pre_impact"), {"blue", "red"});
  ExpectTotals(rows, "after", WindowTotals(rec, "post_impact"), {"blue", "red"});
  const Json& window = rec["impact"]["window_average"];
  const Printed pb = Parse(Row(rows, "total", "before")[5]);
  ExpectRounded(pb.value, pb.places,
                std::hypot(window["momentum_before_Ns"][0].get<double>(),
                           window["momentum_before_Ns"][1].get<double>()),
                0.5, "momentum_before_Ns");
  const Printed kb = Parse(Row(rows, "total", "before")[6]);
  ExpectRounded(kb.value, kb.places, window["kinetic_energy_before_J"], 0.5, "kinetic before");
  EXPECT_EQ(text.find("Angular momentum"), std::string::npos);
  ExpectWordsAndDiagram(summary, text);
  ExpectDigitsSupported(text);
}

TEST(Summary, ASimulatedCollisionConservesMomentumExactlyAndNamesTheEnergyLost) {
  const FolderContents c =
      Folder("t-bone", {"events.json", "trajectory.csv", "scenario.resolved.yaml"});
  const Json ev = Json::parse(c.files.at("events.json"));
  const Json& col = ev["collisions"][0];
  const std::string summary = SummaryOf(ReportHtml(c));
  const std::string text = TextOf(summary);
  EXPECT_NE(text.find("momentum is conserved: the total is the same before and after"),
            std::string::npos)
      << text;
  const auto rows = RowsOf(summary);
  const double p = std::hypot(col["momentum_before_Ns"][0].get<double>(),
                              col["momentum_before_Ns"][1].get<double>());
  for (const char* side : {"before", "after"}) {
    const Printed total = Parse(Row(rows, "total", side)[5]);
    ExpectRounded(total.value, total.places, p, 0.5, side);
    EXPECT_TRUE(std::isnan(total.sigma));  // the simulator's numbers have none
  }
  // The energy lost as the sentence says it, from the table's totals.
  double ke[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    for (const char* n : {"red", "blue"}) {
      const Json& v = col[k == 0 ? "before" : "after"][n];
      // scenario.resolved.yaml: 0.6 kg each.
      ke[k] += 0.5 * 0.6 *
               (std::pow(v["vx_mps"].get<double>(), 2) + std::pow(v["vy_mps"].get<double>(), 2));
    }
  }
  char lost[64];
  std::snprintf(lost, sizeof lost, "inelastic: %.1f %% of the kinetic energy was lost",
                100 * (ke[0] - ke[1]) / ke[0]);
  EXPECT_NE(text.find(lost), std::string::npos) << lost << "\n" << text;
  double sum = 0;
  const Printed total = Parse(Row(rows, "total", "before")[6]);
  for (const char* n : {"red", "blue"}) {
    sum += Units(Parse(Row(rows, n, "before")[6]).value, total.places);
  }
  EXPECT_EQ(sum, Units(total.value, total.places));
  EXPECT_FALSE(std::regex_search(text, std::regex("[0-9][eE][-+]?[0-9]")));
}

}  // namespace
}  // namespace crashlab::report

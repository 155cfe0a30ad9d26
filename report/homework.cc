// The report's homework sections (report/sections.h): a graded class
// (`crashlab homework check`: summary.json, grades.csv), its answers against
// the key; an assignment (`crashlab homework make`: key.csv), its key.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "report/sections.h"

namespace crashlab::report {
namespace {

constexpr double kHistogramReach = 5.0;  // tolerances either side of the key
constexpr double kBinWidth = 0.5;        // of a tolerance

Cell Plain(const std::string& text, const std::string& source = "") {
  return {text, source, false};
}

std::string Counted(const JsonNode& list, const char* field) {
  std::string text;
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const JsonNode e = list.At(i);
    text += (text.empty() ? "" : "; ") + e[field].String() + " \xC3\x97" +
            FormatNumber(e["count"].Number(), 6);
  }
  return text.empty() ? "-" : text;
}

// The class's answers to one question against the key: (answer - key) /
// tolerance, so that every student's variant reads on one axis, in bars
// stacked by credit (full, partial, none); beyond the reach, in the end bins.
std::string AnswerHistogram(const CsvTable& g, const std::string& question, int* plotted) {
  const int q = g.RequireColumn("question"), credit = g.RequireColumn("credit");
  const int answer = g.RequireColumn("answer_si"), key = g.RequireColumn("key_si");
  const int tol = g.RequireColumn("tolerance_si");
  const int bins = static_cast<int>(2 * kHistogramReach / kBinWidth) + 2;
  std::vector<std::array<int, 3>> count(static_cast<std::size_t>(bins), {0, 0, 0});
  *plotted = 0;
  for (std::size_t r = 0; r < g.Rows(); ++r) {
    if (g.Text(r, q) != question) continue;
    const double a = g.Number(r, answer), k = g.Number(r, key), t = g.Number(r, tol);
    if (!std::isfinite(a) || !std::isfinite(k) || !(t > 0.0)) continue;
    const double z = (a - k) / t;
    int bin = 0;
    if (z >= kHistogramReach) {
      bin = bins - 1;
    } else if (z > -kHistogramReach) {
      bin = 1 + static_cast<int>(std::floor((z + kHistogramReach) / kBinWidth));
    }
    const double c = g.Number(r, credit);
    count[static_cast<std::size_t>(bin)][c >= 1.0 ? 0 : c > 0.0 ? 1 : 2] += 1;
    ++*plotted;
  }
  SvgPlot::Options o;
  o.title = "Answers to '" + question + "' against the key";
  o.x_label = "(answer - key) / tolerance   (end bins: beyond \xC2\xB1" +
              FormatNumber(kHistogramReach, 2) + ")";
  o.y_label = "students";
  o.height_px = 300;
  o.include_y = {0.0};
  SvgPlot plot(o);
  // The baseline over the whole reach, so that every question's plot has the
  // same axis: -reach - a bin (the end bin) to reach + a bin.
  Style base;
  base.color = "#999999";
  base.width_px = 1.0;
  plot.Polyline({{-kHistogramReach - kBinWidth, 0.0}, {kHistogramReach + kBinWidth, 0.0}}, base);
  const struct {
    const char* label;
    const char* color;
  } kinds[] = {{"full credit", "#2ca02c"}, {"partial credit", "#ff7f0e"}, {"no credit", "#7f7f7f"}};
  for (int b = 0; b < bins; ++b) {
    const double x0 = b == 0          ? -kHistogramReach - kBinWidth
                      : b == bins - 1 ? kHistogramReach
                                      : -kHistogramReach + (b - 1) * kBinWidth;
    double y = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int n = count[static_cast<std::size_t>(b)][static_cast<std::size_t>(k)];
      if (n == 0) continue;
      Style s;
      s.color = kinds[k].color;
      s.fill_opacity = 0.85;
      s.width_px = 0.5;
      s.label = kinds[k].label;
      s.tooltip = FormatNumber(n, 6) + " " + kinds[k].label +
                  " (grades.csv: answer_si, key_si, "
                  "tolerance_si, credit)";
      plot.Polygon({{x0, y}, {x0 + kBinWidth, y}, {x0 + kBinWidth, y + n}, {x0, y + n}}, s);
      y += n;
    }
  }
  Style edge;
  edge.color = "#2ca02c";
  edge.dash = "4 3";
  edge.label = "the tolerance";
  double top = 1.0;
  for (const auto& c : count) top = std::max(top, static_cast<double>(c[0] + c[1] + c[2]));
  plot.Polyline({{-1.0, 0.0}, {-1.0, top}}, edge);
  edge.label.clear();
  plot.Polyline({{1.0, 0.0}, {1.0, top}}, edge);
  return plot.Render();
}

// Each student's score and every answer short of full credit, with the slip
// grades.csv names for it ("no answer" for a blank): the row a teacher reads
// to a student. The name is the roster's (summary.json's scores[].name, absent
// from a summary written before it was added: "-").
void StudentsTable(const JsonNode& scores, const CsvTable* grades, HtmlPage& page) {
  std::map<std::string, std::string> missed;
  if (grades != nullptr) {
    const int student = grades->RequireColumn("student");
    const int question = grades->RequireColumn("question");
    const int credit = grades->RequireColumn("credit"), slip = grades->RequireColumn("slip");
    const int feedback = grades->RequireColumn("feedback");
    for (std::size_t r = 0; r < grades->Rows(); ++r) {
      const double c = grades->Number(r, credit);
      if (!(c < 1.0)) continue;
      const std::string& named = grades->Text(r, slip);
      const std::string why = !named.empty()                             ? named
                              : grades->Text(r, feedback) == "no answer" ? "no answer"
                                                                         : "no slip named";
      std::string& text = missed[grades->Text(r, student)];
      text += (text.empty() ? "" : "; ") + grades->Text(r, question) + " (credit " +
              FormatNumber(c, 3) + "): " + why;
    }
  }
  Table t;
  t.header = {"student", "name", "score", "of points", "answers short of full credit: the slip"};
  for (std::size_t i = 0; i < scores.Size(); ++i) {
    const JsonNode e = scores.At(i);
    const std::string id = e["student"].String();
    const std::string name = e.Has("name") ? e["name"].String() : "";
    const auto m = missed.find(id);
    Cell score{FormatNumber(e["score"].Number(), 6), e["score"].Source(), true};
    if (e["points"].Number() > 0.0) {
      score.bar = std::clamp(e["score"].Number() / e["points"].Number(), 0.0, 1.0);
    }
    t.rows.push_back({Plain(id, e["student"].Source()),
                      Plain(name.empty() ? "-" : name, e.Has("name") ? e["name"].Source() : ""),
                      score,
                      {FormatNumber(e["points"].Number(), 6), e["points"].Source(), true},
                      Plain(m == missed.end() ? "-" : m->second,
                            "grades.csv: student, question, credit, slip, feedback")});
  }
  t.source = scores.Source() + "; grades.csv: credit, slip";
  page.AddTable(t);
}

}  // namespace

void HomeworkClassSection(const Folder& f, HtmlPage& page) {
  if (!f.homework_summary) return;
  const JsonNode s = *f.homework_summary;
  page.Heading("The class: " + s["homework"].String());
  page.Paragraph(FormatNumber(s["students"].Number(), 6) + " students graded from " +
                 FormatNumber(s["submissions"].Number(), 6) + " submission(s), " +
                 FormatNumber(s["bad_files"].Number(), 6) + " bad file(s); mean score " +
                 FormatNumber(s["mean_score"].Number(), 3) + " of " +
                 FormatNumber(s["total_points"].Number(), 4) + " points.");
  page.Source(s.Source() + ": students, submissions, bad_files, mean_score, total_points");
  Table t;
  t.header = {"question", "asks", "answered", "mean credit", "full credit", "common wrong answers",
              "slips"};
  const JsonNode questions = s["questions"];
  for (std::size_t i = 0; i < questions.Size(); ++i) {
    const JsonNode q = questions.At(i);
    Cell mean{FormatNumber(q["mean_credit"].Number(), 3), q["mean_credit"].Source(), true};
    mean.bar = std::clamp(q["mean_credit"].Number(), 0.0, 1.0);
    t.rows.push_back(
        {Plain(q["id"].String(), q["id"].Source()),
         Plain(q["text"].String(), q["text"].Source()),
         {FormatNumber(q["answered"].Number(), 6), q["answered"].Source(), true},
         mean,
         {FormatNumber(q["full_credit"].Number(), 6), q["full_credit"].Source(), true},
         Plain(Counted(q["common_wrong_answers"], "answer"), q["common_wrong_answers"].Source()),
         Plain(Counted(q["slips"], "slip"), q["slips"].Source())});
  }
  t.source = questions.Source();
  page.AddTable(t);
  if (s.Has("scores")) {
    page.Subheading("Each student");
    StudentsTable(s["scores"], f.grades ? &*f.grades : nullptr, page);
  }
  if (f.grades && f.grades->Column("answer_si") >= 0) {
    page.Paragraph(
        "Each student's answer against their own key (every student has their own variant): "
        "how many tolerances it is off, so that one axis fits the class. Inside the dashed "
        "lines is full credit.");
    for (std::size_t i = 0; i < questions.Size(); ++i) {
      int plotted = 0;
      const std::string id = questions.At(i)["id"].String();
      const std::string svg = AnswerHistogram(*f.grades, id, &plotted);
      if (plotted > 0) page.Svg(svg);
    }
    page.Source("grades.csv: answer_si, key_si, tolerance_si, credit (numeric answers only)");
  }
  std::vector<std::string> errors;
  const JsonNode e = s["errors"];
  for (std::size_t i = 0; i < e.Size(); ++i) {
    errors.push_back(e.At(i)["file"].String() + ": " + e.At(i)["error"].String());
  }
  if (!errors.empty()) {
    page.Subheading("Files that were not graded");
    page.List(errors, "warnings");
    page.Source(e.Source());
  }
}

void HomeworkKeySection(const Folder& f, HtmlPage& page) {
  if (!f.homework_key) return;
  const CsvTable& k = *f.homework_key;
  const int student = k.RequireColumn("student"), question = k.RequireColumn("question");
  const int answer = k.RequireColumn("answer"), sigma = k.Column("sigma_si");
  page.Heading("The key");
  page.Paragraph(
      "Every student's own answers (their variant's), as key.csv holds them; key.csv is itself "
      "an answers file: checking it gives full credit.");
  Table t;
  t.header = {"student", "question", "key", "1\xCF\x83 [SI]"};
  for (std::size_t r = 0; r < k.Rows(); ++r) {
    t.rows.push_back({Plain(k.Text(r, student)), Plain(k.Text(r, question)),
                      Plain(k.Text(r, answer), "key.csv row " + std::to_string(r + 1)),
                      Plain(sigma >= 0 && !k.Text(r, sigma).empty() ? k.Text(r, sigma) : "-")});
  }
  t.source = "key.csv";
  page.AddTable(t);
}

}  // namespace crashlab::report

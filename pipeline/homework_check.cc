// crashlab homework check: a class's submissions graded against the key.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/output_dir.h"
#include "homework/submissions.h"
#include "pipeline/homework.h"
#include "pipeline/homework_internal.h"
#include "video/trk.h"

namespace crashlab::pipeline {
namespace {

using homework::Json;

std::string Fmt(double v, int digits = 4) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

struct KeyStudent {
  std::string id, name, email, section;
  std::map<std::string, homework::KeyValue> values;  // question id -> key
};

struct Key {
  std::string source, homework;
  std::vector<homework::Question> questions;
  std::vector<KeyStudent> students;
  std::optional<homework::ClipInfo> clip;
};

Key LoadKey(const std::string& path) {
  const std::string text = core::ReadInputFile(path, "homework key");
  Key k;
  k.source = path;
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    throw core::InputError(path, 0, "",
                           std::string("not a key (key.json of homework make): ") + e.what());
  }
  if (!j.is_object() || !j.contains("crashlab_homework_key")) {
    throw core::InputError(path, 0, "crashlab_homework_key",
                           "not a key: homework make writes key.json (key.csv is for reading)");
  }
  try {
    k.homework = j.at("homework").get<std::string>();
    const Json& qs = j.at("questions");
    for (std::size_t i = 0; i < qs.size(); ++i) {
      k.questions.push_back(
          homework::QuestionFromJson(qs[i], path, "questions[" + std::to_string(i) + "]"));
    }
    if (j.contains("clip")) k.clip = homework::ClipFromJson(j.at("clip"), path);
    const Json& ss = j.at("students");
    for (std::size_t i = 0; i < ss.size(); ++i) {
      const Json& s = ss[i];
      const std::string field = "students[" + std::to_string(i) + "]";
      KeyStudent st;
      st.id = s.at("student").get<std::string>();
      st.name = s.value("name", "");
      st.email = s.value("email", "");
      st.section = s.value("section", "");
      for (const homework::Question& q : k.questions) {
        homework::KeyValue v = homework::KeyValueFromJson(s.at("key").at(q.id).at("truth"), path,
                                                          field + ".key." + q.id);
        v.dimension = q.dimension;
        st.values[q.id] = v;
      }
      k.students.push_back(st);
    }
  } catch (const Json::exception& e) {
    throw core::InputError(path, 0, "", std::string("not a key: ") + e.what());
  }
  return k;
}

struct Row {
  std::string student, question, answer, key, tolerance, feedback, slip, source;
  double credit = 0.0;
  std::string wrong_as;  // the answer as the summary groups wrong ones
  // Numeric questions: the answer, the key and the tolerance in SI (a
  // vector's magnitude), for plotting the class against the key.
  std::string answer_si, key_si, tolerance_si;
};

std::string Si(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

Row GradeOne(const KeyStudent& st, const homework::Question& q, const homework::Submissions& subs) {
  const homework::KeyValue& k = st.values.at(q.id);
  Row r;
  r.student = st.id;
  r.question = q.id;
  r.key = homework::KeyAnswerText(k, homework::kKeyDigits);
  const bool text = q.dimension == homework::Dimension::kText;
  r.tolerance = text ? "exact" : homework::FormatInUnit(homework::Tolerance(k, q.rule), q.unit, 4);
  if (!text) {
    r.key_si = Si(k.value_si);
    r.tolerance_si = Si(homework::Tolerance(k, q.rule));
  }
  const auto s = subs.answers.find(st.id);
  const homework::AnswerEntry* a = nullptr;
  if (s != subs.answers.end()) {
    const auto e = s->second.find(q.id);
    if (e != s->second.end()) a = &e->second;
  }
  if (!a) {
    r.feedback = "no answer";
    return r;
  }
  r.answer = a->text;
  r.source = a->source;
  const homework::Grade g = homework::GradeAnswer(a->text, k, q.rule, a->sigma_si);
  if (!text) {
    r.tolerance = homework::FormatInUnit(g.tolerance_si, q.unit, 4);
    r.tolerance_si = Si(g.tolerance_si);
    if (g.answer_si) r.answer_si = Si(*g.answer_si);
  }
  r.credit = g.credit;
  r.feedback = g.feedback;
  r.slip = g.slip;
  if (g.credit < 1.0) {
    r.wrong_as =
        g.answer_si ? homework::FormatInUnit(*g.answer_si, q.unit, 3) : a->text.substr(0, 40);
  }
  return r;
}

Json QuestionSummary(const homework::Question& q, const std::vector<Row>& rows, std::string& csv) {
  int answered = 0, full = 0, n = 0;
  double sum = 0.0;
  std::map<std::string, int> wrong, slips;
  for (const Row& r : rows) {
    if (r.question != q.id) continue;
    ++n;
    sum += r.credit;
    if (!r.answer.empty()) ++answered;
    if (r.credit == 1.0) ++full;
    if (!r.wrong_as.empty()) ++wrong[r.wrong_as];
    if (!r.slip.empty() && r.credit < 1.0) ++slips[r.slip];
  }
  auto top = [](const std::map<std::string, int>& m, const char* label) {
    std::vector<std::pair<std::string, int>> v(m.begin(), m.end());
    std::stable_sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.second > b.second; });
    if (v.size() > 5) v.resize(5);
    Json j = Json::array();
    for (const auto& [k, c] : v) j.push_back({{label, k}, {"count", c}});
    return j;
  };
  const Json wrong_j = top(wrong, "answer"), slips_j = top(slips, "slip");
  auto joined = [](const Json& j, const char* label) {
    std::string s;
    for (const Json& e : j)
      s += (s.empty() ? "" : "; ") + e[label].get<std::string>() + " (" +
           std::to_string(e["count"].get<int>()) + ")";
    return s;
  };
  const double mean = n ? sum / n : 0.0;
  csv += core::CsvLine({q.id, std::to_string(n), std::to_string(answered), Fmt(mean),
                        std::to_string(full), joined(wrong_j, "answer"), joined(slips_j, "slip")});
  return {{"id", q.id},
          {"text", q.text},
          {"quantity", q.quantity},
          {"students", n},
          {"answered", answered},
          {"mean_credit", mean},
          {"full_credit", full},
          {"common_wrong_answers", wrong_j},
          {"slips", slips_j}};
}

}  // namespace

void HomeworkCheckOptions::Check() const {
  if (key.empty())
    throw core::InputError("", 0, "KEY", "the key (key.json of homework make) is needed");
  core::CheckOutputFolder(out);
}

// A student's id as a file name: characters other than letters, digits,
// '.', '-' and '_' become '_'.
std::string FileNameOf(const std::string& id) {
  std::string name = id;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  }
  return name.empty() || name[0] == '.' ? "_" + name : name;
}

// A Markdown table cell: '|' escaped, line breaks as spaces.
std::string Cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c == '\n' || c == '\r' ? ' ' : c;
    }
  }
  return out.empty() ? "-" : out;
}

// The feedback to hand back to one student (feedback/<student>.md): their
// score and, per question, their answer, the key, the credit and why.
std::string FeedbackOf(const std::string& homework, const KeyStudent& st, double score,
                       double points, const std::vector<Row>& rows) {
  std::string md = "# " + homework + ": " +
                   (st.name.empty() ? st.id : st.name + " (" + st.id + ")") +
                   "\n\nScore: " + Fmt(score, 4) + " of " + Fmt(points, 4) + " points.\n\n" +
                   "| question | your answer | key | credit | feedback |\n|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    if (r.student != st.id) continue;
    md += "| " + Cell(r.question) + " | " + Cell(r.answer) + " | " + Cell(r.key) + " | " +
          Fmt(r.credit, 3) + " | " + Cell(r.feedback) + " |\n";
  }
  return md;
}

HomeworkCheckOutput HomeworkCheck(const HomeworkCheckOptions& options) {
  options.Check();
  const Key key = LoadKey(options.key);
  homework::KeyContext ctx;
  for (const KeyStudent& s : key.students) ctx.students.insert(s.id);
  ctx.questions = key.questions;
  ctx.outcome_of_project = [&key](const std::string& text, const std::string& source) {
    if (!key.clip) {
      // The project is read first, so that a hostile one is named for what it is.
      video::TrkOptions any_unit;
      any_unit.length_unit = "m";
      try {
        video::ParseTrk(text, source, any_unit);
      } catch (const core::InputError& e) {
        if (e.field() != "length_unit") throw;
      }
      throw core::InputError(
          source, 0, "", "a Tracker project answers only a clip's homework; this key's is not one");
    }
    return hw::OutcomeFromTrk(text, source, *key.clip);
  };
  homework::Submissions subs;
  for (const std::string& path : options.answers) homework::ReadSubmissionFile(path, ctx, subs);

  std::vector<Row> rows;
  std::string grades =
      "student,question,answer,key,tolerance,credit,feedback,slip,source,answer_si,key_si,"
      "tolerance_si\n";
  double total_points = 0.0;
  for (const homework::Question& q : key.questions) total_points += q.points;
  std::string gradebook_header = key.homework + " (" + Fmt(total_points) + ")";
  std::string gradebook =
      core::CsvLine({"Student", "ID", "SIS User ID", "SIS Login ID", "Section", gradebook_header});
  gradebook += core::CsvLine({"Points Possible", "", "", "", "", Fmt(total_points)});
  Json per_student = Json::array();
  std::map<std::string, std::string> feedback;  // file -> text
  double score_sum = 0.0;
  for (const KeyStudent& st : key.students) {
    double score = 0.0;
    for (const homework::Question& q : key.questions) {
      Row r = GradeOne(st, q, subs);
      score += r.credit * q.points;
      grades +=
          core::CsvLine({r.student, r.question, r.answer, r.key, r.tolerance, Fmt(r.credit),
                         r.feedback, r.slip, r.source, r.answer_si, r.key_si, r.tolerance_si});
      rows.push_back(r);
    }
    score_sum += score;
    gradebook += core::CsvLine(
        {st.name.empty() ? st.id : st.name, "", st.id, st.email, st.section, Fmt(score, 6)});
    per_student.push_back(
        {{"student", st.id}, {"name", st.name}, {"score", score}, {"points", total_points}});
    std::string file = "feedback/" + FileNameOf(st.id) + ".md";
    for (int k = 2; feedback.count(file) > 0; ++k) {  // two ids alike as file names
      file = "feedback/" + FileNameOf(st.id) + "-" + std::to_string(k) + ".md";
    }
    feedback[file] = FeedbackOf(key.homework, st, score, total_points, rows);
  }
  std::string summary_csv =
      "question,students,answered,mean_credit,full_credit,common_wrong_answers,slips\n";
  Json questions = Json::array();
  for (const homework::Question& q : key.questions)
    questions.push_back(QuestionSummary(q, rows, summary_csv));
  std::string errors = "file,line,field,error\n";
  Json errors_j = Json::array();
  HomeworkCheckOutput o;
  for (const homework::ErrorRow& e : subs.errors) {
    errors += core::CsvLine({e.file, std::to_string(e.line), e.field, e.message});
    errors_j.push_back(
        {{"file", e.file}, {"line", e.line}, {"field", e.field}, {"error", e.message}});
    o.errors.push_back(e.file + ": " + e.message);
  }
  o.students = static_cast<int>(key.students.size());
  o.submissions = subs.files;
  o.bad_files = subs.bad_files;
  o.total_points = total_points;
  o.mean_score = o.students ? score_sum / o.students : 0.0;
  const Json summary = {{"homework", key.homework},   {"key", options.key},
                        {"students", o.students},     {"submissions", o.submissions},
                        {"bad_files", o.bad_files},   {"total_points", total_points},
                        {"mean_score", o.mean_score}, {"questions", questions},
                        {"scores", per_student},      {"errors", errors_j}};
  core::OutputDir out(options.out);
  out.Write("grades.csv", grades);
  out.Write("summary.json", summary.dump(2) + "\n");
  out.Write("summary.csv", summary_csv);
  out.Write("gradebook.csv", gradebook);
  out.Write("errors.csv", errors);
  out.Folder("feedback");
  for (const auto& [file, text] : feedback) out.Write(file, text);
  out.Commit();
  return o;
}

}  // namespace crashlab::pipeline

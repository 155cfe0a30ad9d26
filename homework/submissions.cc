// Reading submissions: answer files, Tracker projects and zips of them.
#include "homework/submissions.h"

#include <filesystem>

#include "core/csv.h"
#include "core/error.h"
#include "core/input_file.h"
#include "core/yaml_reader.h"
#include "core/zip_archive.h"

namespace crashlab::homework {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Quoted(const std::string& s) {
  std::string q = "'";
  q.append(s, 0, 64);
  q += "'";
  return q;
}

AnswerEntry Entry(std::string text, double sigma_si = 0.0) {
  AnswerEntry e;
  e.text = std::move(text);
  e.sigma_si = sigma_si;
  return e;
}

// A zip entry's name as messages show it: control characters as '?', at most
// 120 bytes, quoted when it is not safe (it is never used as a path).
std::string Printable(const std::string& name) {
  std::string p;
  for (unsigned char c : name.substr(0, 120))
    p += c < 0x20 || c == 0x7f ? '?' : static_cast<char>(c);
  return SafeEntryName(name) ? p : "\"" + p + "\"";
}

std::string Extension(const std::string& name) {
  return Lower(fs::path(name).extension().string());
}

// One answer, checked against the key's students and questions.
void Add(const std::string& source, int line, const std::string& student,
         const std::string& question, AnswerEntry entry, const KeyContext& key, Submissions& s) {
  if (!key.students.count(student)) {
    s.errors.push_back({source, line, "student", Quoted(student) + " is not in the key"});
    return;
  }
  bool known = false;
  for (const Question& q : key.questions) known = known || q.id == question;
  if (!known) {
    s.errors.push_back(
        {source, line, "question", Quoted(question) + " is not a question of the key"});
    return;
  }
  auto& slot = s.answers[student];
  if (slot.count(question)) {
    s.errors.push_back({source, line, "question",
                        student + " answered " + question + " again; the answer of " +
                            slot[question].source + " is kept"});
    return;
  }
  entry.source = source;
  slot[question] = entry;
}

void ReadCsvAnswers(const std::string& text, const std::string& source, const KeyContext& key,
                    Submissions& s) {
  const std::vector<core::CsvRow> rows =
      core::ParseCsv(text, source, {.unguard_formulas = true, .max_rows = 100000});
  if (rows.empty()) throw core::InputError(source, 0, "", "empty: expected a header row");
  const int st = core::CsvColumn(rows[0], "student"), q = core::CsvColumn(rows[0], "question"),
            a = core::CsvColumn(rows[0], "answer");
  if (st < 0 || q < 0 || a < 0) {
    throw core::InputError(source, rows[0].line, "",
                           "expected the columns student, question, answer in the header");
  }
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const core::CsvRow& r = rows[i];
    const int need = std::max({st, q, a});
    if (static_cast<int>(r.fields.size()) <= need) {
      s.errors.push_back({source, r.line, "", "too few fields"});
      continue;
    }
    if (r.fields[a].empty()) continue;  // left blank
    Add(source, r.line, r.fields[st], r.fields[q], Entry(r.fields[a]), key, s);
  }
}

// A JSON or YAML document's answers: {student, answers: {q: a}} or
// {students: [{student, answers}]}; other fields (a key's) are ignored.
void ReadAnswerTree(const Json& root, const std::string& source, const KeyContext& key,
                    Submissions& s) {
  auto one = [&](const Json& e, const std::string& where) {
    if (!e.is_object() || !e.contains("student") || !e["student"].is_string() ||
        !e.contains("answers") || !e["answers"].is_object()) {
      throw core::InputError(source, 0, where,
                             "expected student: ID and answers: {QUESTION: ANSWER}");
    }
    for (const auto& [q, a] : e["answers"].items()) {
      if (a.is_null()) continue;
      const std::string text = a.is_string() ? a.get<std::string>() : a.dump();
      Add(source, 0, e["student"].get<std::string>(), q, Entry(text), key, s);
    }
  };
  if (root.is_object() && root.contains("students") && root["students"].is_array()) {
    for (std::size_t i = 0; i < root["students"].size(); ++i)
      one(root["students"][i], "students[" + std::to_string(i) + "]");
  } else {
    one(root, "");
  }
}

Json JsonOfYaml(const YAML::Node& n) {
  if (n.IsMap()) {
    Json j = Json::object();
    for (const auto& kv : n) j[kv.first.Scalar()] = JsonOfYaml(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    Json j = Json::array();
    for (const auto& e : n) j.push_back(JsonOfYaml(e));
    return j;
  }
  if (n.IsScalar()) return n.Scalar();
  return nullptr;
}

// JSON nested deeper than this is refused before it is parsed (the parser
// recurses).
void CheckJsonDepth(const std::string& text, const std::string& source) {
  int depth = 0, line = 1;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') ++depth;
    if (c == ']' || c == '}') --depth;
    if (depth > 64) throw core::InputError(source, line, "", "nested more than 64 levels deep");
  }
}

void ReadTrkAnswers(const std::string& text, const std::string& source, const std::string& name,
                    const KeyContext& key, Submissions& s) {
  CRASHLAB_CHECK(static_cast<bool>(key.outcome_of_project), "a reader of Tracker projects given");
  const Outcome o = key.outcome_of_project(text, source);
  const std::string student = fs::path(name).stem().string();
  for (const Question& q : key.questions) {
    const std::optional<KeyValue> v = Evaluate(o, q, nullptr);
    if (!v) continue;  // not what marks tell (a controller)
    Add(source, 0, student, q.id, Entry(KeyAnswerText(*v), v->sigma_si.value_or(0.0)), key, s);
  }
}

// One file's bytes, by its name's extension; throws InputError for a bad one.
void ReadBytes(const std::string& name, const std::string& source, const std::string& text,
               const KeyContext& key, Submissions& s) {
  const std::string ext = Extension(name);
  if (ext == ".csv") {
    ReadCsvAnswers(text, source, key, s);
  } else if (ext == ".yaml" || ext == ".yml") {
    ReadAnswerTree(JsonOfYaml(core::ParseYaml(text, source)), source, key, s);
  } else if (ext == ".json") {
    if (const int bad = core::FirstLineNotText(core::WithoutByteOrderMark(text)); bad != 0)
      throw core::InputError(source, bad, "", "not UTF-8 text (binary data, or another encoding)");
    CheckJsonDepth(text, source);
    Json root;
    try {
      root = Json::parse(core::WithoutByteOrderMark(text));
    } catch (const Json::exception& e) {
      throw core::InputError(source, 0, "", std::string("not JSON: ") + e.what());
    }
    ReadAnswerTree(root, source, key, s);
  } else if (ext == ".trk") {
    ReadTrkAnswers(text, source, name, key, s);
  } else {
    throw core::InputError(source, 0, "",
                           "not an answers file: expected .csv, .yaml, .yml, .json, .trk or .zip");
  }
}

void ReadZip(const std::string& path, const KeyContext& key, Submissions& s) {
  std::optional<core::ZipArchive> opened;
  try {
    opened.emplace(path);
  } catch (const core::InputError& e) {
    throw core::InputError(path, 0, "", "not a zip archive");
  }
  const core::ZipArchive& zip = *opened;
  const std::vector<std::string> names = zip.Names();
  if (static_cast<int>(names.size()) > kMaxZipEntries) {
    throw core::InputError(path, 0, "", "more than " + std::to_string(kMaxZipEntries) + " entries");
  }
  std::size_t total = 0;
  for (long i = 0; i < static_cast<long>(names.size()); ++i) {
    const std::string& n = names[i];
    const std::string source = path + ":" + Printable(n);
    if (!n.empty() && n.back() == '/') continue;  // a folder
    if (n.rfind("__MACOSX/", 0) == 0) continue;   // a Mac's resource forks
    ++s.files;
    try {
      if (!SafeEntryName(n)) {
        throw core::InputError(source, 0, "",
                               "an entry whose name leaves the archive's folder (absolute, '..', "
                               "a backslash or a control character): refused, nothing written");
      }
      if (Extension(n) == ".zip") throw core::InputError(source, 0, "", "a zip inside a zip");
      const std::string bytes = zip.Read(i, core::kMaxInputFileBytes);
      total += bytes.size();
      if (total > kMaxZipTotalBytes) {
        throw core::InputError(path, 0, "",
                               "more than " + std::to_string(kMaxZipTotalBytes >> 20) +
                                   " MiB uncompressed; the rest is not read");
      }
      ReadBytes(n, source, std::string(core::WithoutByteOrderMark(bytes)), key, s);
    } catch (const core::InputError& e) {
      s.errors.push_back({e.file().empty() ? source : e.file(), e.line(), e.field(), e.message()});
      ++s.bad_files;
      if (total > kMaxZipTotalBytes) return;
    } catch (const std::exception& e) {
      s.errors.push_back({source, 0, "", std::string("could not be read: ") + e.what()});
      ++s.bad_files;
    }
  }
}

}  // namespace

bool SafeEntryName(const std::string& name) {
  if (name.empty() || name.size() > 255 || name[0] == '/') return false;
  if (name.find('\\') != std::string::npos || name.find(':') != std::string::npos) return false;
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) return false;
  }
  for (const fs::path& part : fs::path(name)) {
    if (part == "..") return false;
  }
  return true;
}

void ReadSubmissionFile(const std::string& path, const KeyContext& key, Submissions& s) {
  try {
    if (Extension(path) == ".zip") {
      std::error_code ec;
      if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) > kMaxZipTotalBytes) {
        throw core::InputError(path, 0, "",
                               "larger than " + std::to_string(kMaxZipTotalBytes >> 20) + " MiB");
      }
      ReadZip(path, key, s);
      return;
    }
    ++s.files;
    ReadBytes(path, path, core::ReadInputFile(path, "submission"), key, s);
  } catch (const core::InputError& e) {
    s.errors.push_back({e.file().empty() ? path : e.file(), e.line(), e.field(), e.message()});
    ++s.bad_files;
  } catch (const std::exception& e) {
    // Not a parser's InputError: still this file's fault as far as the class is concerned.
    s.errors.push_back({path, 0, "", std::string("could not be read: ") + e.what()});
    ++s.bad_files;
  }
}

}  // namespace crashlab::homework

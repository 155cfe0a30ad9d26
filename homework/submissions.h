// Reading a class's submissions for homework check: answer files (CSV, YAML,
// JSON), students' Tracker projects (.trk), and zip archives of them. Every
// file is untrusted: size-capped, its text checked, a zip's entry names never
// used as paths, and each bad file one error row, never an exception.
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "homework/key.h"

namespace crashlab::homework {

struct AnswerEntry {
  std::string text;
  double sigma_si = 0.0;  // the answer's own 1-sigma (a .trk's fit), 0: none
  std::string source;     // the file (or "archive.zip:entry") it came from
};

struct ErrorRow {
  std::string file;
  int line = 0;
  std::string field;
  std::string message;
};

struct KeyContext {
  std::set<std::string> students;
  std::vector<Question> questions;
  // A student's Tracker project (its text, `source` naming it) as the
  // outcome its marks imply, or a core::InputError: where the key is a clip's,
  // the marks fitted (an estimation stage, so given by the caller); empty: a
  // .trk answers nothing.
  std::function<Outcome(const std::string& text, const std::string& source)> outcome_of_project;
};

struct Submissions {
  // student -> question id -> the answer
  std::map<std::string, std::map<std::string, AnswerEntry>> answers;
  std::vector<ErrorRow> errors;
  int files = 0;      // files (and zip entries) read
  int bad_files = 0;  // of them refused whole
};

// The largest zip entry read, and all of a zip's entries together [bytes].
inline constexpr std::size_t kMaxZipTotalBytes = std::size_t{256} << 20;
inline constexpr int kMaxZipEntries = 10000;

// Reads the submission at `path` into `into`; never throws for its content.
void ReadSubmissionFile(const std::string& path, const KeyContext& key, Submissions& into);

// Whether a zip entry's name is safe to name anything by: relative, no "..",
// no backslash or control character, at most 255 bytes.
bool SafeEntryName(const std::string& name);

}  // namespace crashlab::homework

// crashlab homework make / check: per-student assignments from one spec (a
// momentum problem, a simulated scenario, or a real clip with its Tracker
// project), one answer key, and the grading of a class's submissions.
// docs/homework.md documents the spec, the roster, the answers, the key and
// every output file. The grading of one answer is homework/grading.h.
#pragma once

#include <string>
#include <vector>

#include "pipeline/progress.h"

namespace crashlab::pipeline {

struct HomeworkMakeOptions {
  std::string spec;    // SPEC.yaml (docs/homework.md)
  std::string roster;  // roster.csv: a `student` column (ids), optional name, email, section
  std::string out;     // output folder: packs/<student>/..., key.json, key.csv
  // Throws core::InputError naming the flag for an empty value.
  void Check() const;
};

struct HomeworkMakeOutput {
  std::string name;  // the homework's
  std::string base;  // "momentum", "scenario" or "clip"
  int students = 0;
  int questions = 0;
  bool rendered = false;  // footage rendered per student
};

// Reads the spec and the roster, makes every student's variant (seeded by a
// hash of the spec's seed and the student's id: the same student always gets
// the same variant, whatever the roster's order), solves, simulates or
// reconstructs it, and writes every pack and the key, committed at once.
// Deterministic: the same spec and roster give the same bytes. Throws
// core::InputError (file, line, field) for a bad spec or roster, before
// anything is written.
HomeworkMakeOutput HomeworkMake(const HomeworkMakeOptions& options, const Progress& progress);

struct HomeworkCheckOptions {
  std::string key;                   // key.json of homework make
  std::vector<std::string> answers;  // CSV, YAML, JSON, .trk files or .zip archives of them
  std::string out;  // grades.csv, summary.json, summary.csv, gradebook.csv, errors.csv
  // Throws core::InputError naming the flag for an empty key or out.
  void Check() const;
};

struct HomeworkCheckOutput {
  int students = 0;         // in the key (every one graded, missing answers as none)
  int submissions = 0;      // answer files read (a zip's entries counted one by one)
  int bad_files = 0;        // files refused, each a row of errors.csv
  double mean_score = 0.0;  // over students, of the total points
  double total_points = 0.0;
  std::vector<std::string> errors;  // "file: message", as errors.csv has them
};

// Grades every submission against the key. A bad submission (unreadable,
// oversized, hostile, of an unknown student) is a row of errors.csv and
// never stops the class; only a bad key or bad options throw
// core::InputError (exit 2).
HomeworkCheckOutput HomeworkCheck(const HomeworkCheckOptions& options);

}  // namespace crashlab::pipeline

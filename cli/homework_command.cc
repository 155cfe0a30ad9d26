// crashlab homework make SPEC --roster CSV --out DIR
// crashlab homework check KEY ANSWERS... --out DIR
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/progress.h"
#include "pipeline/homework.h"

namespace crashlab::cli {
namespace {

void AddMake(CLI::App* homework) {
  auto o = std::make_shared<pipeline::HomeworkMakeOptions>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = homework->add_subcommand(
      "make",
      "Make every student's assignment from SPEC: packs/<student>/ (index.md with the given data "
      "and the questions, given.json, answers.csv to fill in, the trajectory, footage or clip), "
      "and the teacher's key.json and key.csv (docs/homework.md)");
  cmd->add_option("spec", o->spec,
                  "The homework spec (YAML): a base (momentum problem, scenario or real clip with "
                  "its .trk), what varies per student, the questions and their grading rules")
      ->required();
  cmd->add_option("--roster", o->roster,
                  "Roster CSV: a 'student' column of ids (each student's variant is seeded by "
                  "the id), optional name, email, section")
      ->required();
  cmd->add_option("--out", o->out, "Output folder (written atomically)")->required();
  cmd->add_flag("--quiet", *quiet, "No progress bar");
  cmd->callback([o, quiet] {
    pipeline::HomeworkMakeOutput r;
    {
      ProgressBars bars(*quiet);
      r = pipeline::HomeworkMake(*o, bars.Callback());
    }
    std::printf(
        "%s: %d students, %d questions (%s%s)\nwrote %s/{packs/<student>/, key.json, key.csv}\n",
        r.name.c_str(), r.students, r.questions, r.base.c_str(),
        r.rendered ? ", footage rendered" : "", o->out.c_str());
  });
}

void AddCheck(CLI::App* homework) {
  auto o = std::make_shared<pipeline::HomeworkCheckOptions>();
  CLI::App* cmd = homework->add_subcommand(
      "check",
      "Grade a class's submissions against KEY: grades.csv, summary.json, summary.csv, "
      "gradebook.csv (Canvas's layout, which Moodle imports too) and errors.csv (one row per bad "
      "file; a bad file never stops the class)");
  cmd->add_option("key", o->key, "key.json of 'homework make'")->required();
  cmd->add_option("answers", o->answers,
                  "Submissions: answers as CSV (student,question,answer), YAML or JSON; a "
                  "student's Tracker project (.trk, named STUDENT.trk: its marks are fitted); or "
                  "a .zip of them");
  cmd->add_option("--out", o->out, "Output folder (written atomically)")->required();
  cmd->callback([o] {
    const pipeline::HomeworkCheckOutput r = pipeline::HomeworkCheck(*o);
    std::printf("%d students graded from %d submission(s): mean %.2f of %.4g points\n", r.students,
                r.submissions, r.mean_score, r.total_points);
    if (r.bad_files > 0 || !r.errors.empty()) {
      std::printf("%d bad file(s), %zu error row(s) in errors.csv:\n", r.bad_files,
                  r.errors.size());
      for (std::size_t i = 0; i < r.errors.size() && i < 10; ++i)
        std::printf("  %s\n", r.errors[i].c_str());
    }
    std::printf(
        "wrote %s/{grades.csv, summary.json, summary.csv, gradebook.csv, errors.csv, "
        "feedback/STUDENT.md}\n",
        o->out.c_str());
  });
}

}  // namespace

void AddHomeworkCommand(CLI::App& app) {
  CLI::App* cmd = AddSubcommand(app, "homework");
  cmd->require_subcommand(1);
  AddMake(cmd);
  AddCheck(cmd);
}

}  // namespace crashlab::cli

// crashlab momentum PROBLEM.yaml [--answer TEXT] [--json] [--out FILE]
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "pipeline/momentum.h"

namespace crashlab::cli {

void AddMomentumCommand(CLI::App& app) {
  struct Args {
    pipeline::MomentumOptions options;
    double rtol_percent = 2.0;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = AddSubcommand(app, "momentum");
  cmd->add_option("problem", a->options.problem, "Problem file (YAML, see docs/momentum.md)")
      ->required();
  cmd->add_option("--answer", a->options.answer,
                  "Grade a student's answer: \"car2: 12.0 m/s at 53 deg\" (a body, optionally "
                  "'before'/'after'; m/s, cm/s, km/h; deg or rad) or \"energy lost: 880 J\"")
      ->check(CLI::Validator(
          [](std::string& text) {
            // An empty answer is a slip (an unset shell variable), not "no answer".
            return text.find_first_not_of(" \t") == std::string::npos
                       ? std::string(
                             "empty; expected an answer such as \"car2: 12.0 m/s at 53 "
                             "deg\"")
                       : std::string();
          },
          "TEXT"));
  cmd->add_option("--rtol", a->rtol_percent,
                  "Tolerance of a graded speed or energy [%] (widened to 2 sigma where the "
                  "problem gives sigmas)")
      ->capture_default_str();
  cmd->add_option("--atol-deg", a->options.tolerance.heading_atol_deg,
                  "Tolerance of a graded heading [deg]")
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "Print the solution as JSON instead of in words");
  cmd->add_option("--out", a->options.out, "Also write the JSON to this file (atomically)");
  cmd->callback([a] {
    a->options.tolerance.speed_rtol = a->rtol_percent / 100.0;
    a->options.tolerance.energy_rtol = a->rtol_percent / 100.0;
    const pipeline::MomentumOutput output = pipeline::Momentum(a->options);
    const std::string& text = a->json ? output.json : output.words;
    std::fwrite(text.data(), 1, text.size(), stdout);
    if (output.grade) std::printf("%s", output.grade->Text().c_str());
    std::fflush(stdout);
    for (const auto& w : output.solution.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  });
}

}  // namespace crashlab::cli

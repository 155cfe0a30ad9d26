#include "cli/print.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/units.h"
#include "estimation/verdict.h"

namespace crashlab::cli {
namespace {

void PrintSimulationFit(const estimation::SimFitResult& sf, const std::string& out) {
  std::fputs(sf.BriefReport().c_str(), stdout);
  for (const auto& w : sf.warnings) {
    std::fprintf(stderr, "warning (simulation fit): %s\n", w.c_str());
  }
  std::printf("wrote %s\n", (std::filesystem::path(out) / "simulation_fit.json").string().c_str());
}

}  // namespace

void PrintFit(const pipeline::FitOutput& output, const std::string& out,
              const std::vector<std::string>& printed) {
  for (const std::string& s : output.removed_stale) {
    std::printf("removed %s: a previous run's simulation fit, not of these tracks\n",
                (std::filesystem::path(out) / s).string().c_str());
  }
  const estimation::Reconstruction& rec = output.reconstruction;
  for (const std::string& m : output.masses) std::printf("mass: %s\n", m.c_str());
  std::fputs(rec.BriefReport().c_str(), stdout);
  for (const auto& w : rec.warnings) {
    if (std::find(printed.begin(), printed.end(), w) == printed.end()) {
      std::fprintf(stderr, "warning: %s\n", w.c_str());
    }
  }
  std::printf("wrote %s (and motion.csv, for a spreadsheet)\n",
              (std::filesystem::path(out) / "reconstruction.json").string().c_str());
  if (!output.simulation_skipped.empty()) {
    std::printf("simulation in the loop skipped: %s\n", output.simulation_skipped.c_str());
  }
  if (!output.simulation) return;
  PrintSimulationFit(*output.simulation, out);
}

}  // namespace crashlab::cli

// What both executables share: the command table and the error handling.
#include <pthread.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "cli/options.h"
#include "core/error.h"
#include "core/interrupt.h"

namespace crashlab::cli {

const CommandInfo kCommands[] = {
    {"simulate",
     "Simulate a scenario with Bullet; write trajectory.csv, events.json and "
     "scenario.resolved.yaml",
     "crashlab"},
    {"render",
     "Simulate a scenario and render it to realistic footage: footage.mp4 (H.264), camera.yaml "
     "(OpenCV FileStorage) and truth.csv, plus the simulation's trajectory.csv and events.json",
     "crashlab-video"},
    {"calibrate",
     "Write camera.yaml: intrinsics from a checkerboard, the pose above the floor from floor "
     "points (u_px,v_px,x_m,y_m) or ArUco floor tags (id,x_m,y_m,side_m[,heading_deg]), or a "
     "Tracker project's calibration",
     "crashlab-video"},
    {"markers",
     "Printable sheets (SVG, true size, A4 or Letter): the vehicles' ArUco tags, floor tags at "
     "known positions, a ChArUco calibration board",
     "crashlab-video"},
    {"track",
     "Track the vehicles in footage; write tracks.csv (floor metres) and, with --overlay, "
     "overlay.mp4",
     "crashlab-video"},
    {"momentum",
     "Solve a 2D momentum-conservation problem (textbook or homework); print JSON with every "
     "body's speed and heading before and after, energy lost and residuals",
     "crashlab-fit"},
    {"fit",
     "Reconstruct a two-vehicle collision from tracks (trajectory.csv or tracks.csv): impact "
     "time, speeds and headings before and after, delta-v, restitution; write "
     "reconstruction.json",
     "crashlab-fit"},
    {"reconstruct",
     "Track the vehicles in footage (every option of 'track'), then reconstruct the collision "
     "(every option of 'fit'; with a whole scenario, simulation in the loop too); write "
     "tracks.csv, reconstruction.json and simulation_fit.json",
     "crashlab-video"},
    {"identify",
     "Which program is the robot running? Fit every controller hypothesis (love, fear, "
     "aggression, explorer, none, custom, and a student's) to its track under the scenario's "
     "lamps and rank them; write identify.json",
     "crashlab-video"},
    {"experiment",
     "Design the next experiment: the lamp position whose footage best tells the given "
     "controller hypotheses apart; write scenario.yaml, experiment.json and experiment.svg",
     "crashlab-video"},
    {"report",
     "Write DIR/report.html: one self-contained page of an output folder (paths, speeds, the "
     "impact, key frames, results with sigmas and warnings), every number traced to its file",
     "crashlab-video"},
    {"homework",
     "Physics homework: 'make' every student's variant of a momentum problem, a scenario or a "
     "real clip, with the questions and one key; 'check' a class's answers (CSV, YAML, their own "
     "Tracker .trk, zips) against it: grades, summary, gradebook",
     "crashlab-video"},
    {"batch",
     "Many clips reconstructed (track + fit) or scenarios simulated, side by side on every "
     "core: a sub-folder per input, one batch.csv and one page; a failed input never stops the "
     "batch, a finished one is not redone; --shard K/N for one machine's part",
     "crashlab-video"},
    {"sweep",
     "Monte Carlo over a scenario's inputs (--vary FIELD=LOW:HIGH ... --draws N --seed S), each "
     "draw simulated: sweep.csv and a page with the outcome's distributions; --shard K/N",
     "crashlab-video"},
    {"merge",
     "Join the shard folders of one batch or sweep (--shard K/N) into exactly what one machine "
     "writes",
     "crashlab-video"},
    {"demo",
     "The whole pipeline on a bundled scenario: simulate, render, track, reconstruct; print "
     "the recovered initial speeds, headings and impact beside the truth",
     "crashlab-video"},
};
const int kCommandCount = sizeof(kCommands) / sizeof(kCommands[0]);

const CommandInfo* FindCommand(std::string_view name) {
  for (const CommandInfo& c : kCommands) {
    if (name == c.name) return &c;
  }
  return nullptr;
}

CLI::App* AddSubcommand(CLI::App& app, std::string_view name) {
  const CommandInfo* info = FindCommand(name);
  return app.add_subcommand(std::string(name), info ? info->description : "");
}

CLI::Validator FiniteRange(double lo, double hi) {
  const std::string range =
      "[" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || value < lo ||
            value > hi) {
          return "expected a finite number in " + range + ", got " + text;
        }
        return std::string();
      },
      "NUMBER in " + range);
}

void BlockInterrupts() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  // A file-size limit (ulimit -f) makes write() fail, reported as a full
  // disk, instead of killing the process; ignored survives execv too.
  std::signal(SIGXFSZ, SIG_IGN);
}

void PrepareProcess() {
  BlockInterrupts();
  core::InstallInterruptCleanup();
}

void DescribeApp(CLI::App& app) {
  app.name("crashlab");
  app.description(
      "crashlab: stage, film, track and reconstruct crashes between two Braitenberg robots.\n"
      "Run 'crashlab COMMAND --help' for a command's options.");
  app.require_subcommand(1);
}

int RunApp(CLI::App& app, int argc, char** argv) {
  const std::string doing =
      argc > 1 ? std::string("running 'crashlab ") + argv[1] + "'" : std::string("starting");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "crashlab: error: %s\nRun '%s --help' for the options.\n", e.what(),
                 argc > 1 && FindCommand(argv[1]) ? (std::string("crashlab ") + argv[1]).c_str()
                                                  : "crashlab");
    return core::kExitBadInput;
  } catch (const core::InputError& e) {
    std::fprintf(stderr, "crashlab: error: %s\n", e.what());
    return core::kExitBadInput;
  } catch (const core::InternalError& e) {
    std::fprintf(stderr, "crashlab: internal error while %s: %s\n", doing.c_str(), e.what());
    return core::kExitInternalError;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "crashlab: internal error while %s: out of memory\n", doing.c_str());
    return core::kExitInternalError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crashlab: internal error while %s: %s\n", doing.c_str(), e.what());
    return core::kExitInternalError;
  } catch (...) {
    std::fprintf(stderr, "crashlab: internal error while %s: unknown exception\n", doing.c_str());
    return core::kExitInternalError;
  }
  return 0;
}

}  // namespace crashlab::cli

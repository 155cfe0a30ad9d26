// crashlab: forensic analysis of robot car crashes. See README.md.
//
// This executable holds the commands that need no video, so that they start
// in milliseconds; the others run in crashlab-video beside it (the video
// stack loads hundreds of shared libraries).
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/error.h"
#include "core/interrupt.h"

namespace {

// Replaces this process by crashlab-video with the same arguments.
int RunInVideoExecutable(char** argv) {
  std::string self(4096, '\0');
  const ssize_t n = ::readlink("/proc/self/exe", self.data(), self.size() - 1);
  if (n <= 0) {
    std::fprintf(stderr, "crashlab: internal error: cannot find my own executable: %s\n",
                 std::strerror(errno));
    return crashlab::core::kExitInternalError;
  }
  self.resize(static_cast<std::size_t>(n));
  const std::string video = self.substr(0, self.rfind('/') + 1) + "crashlab-video";
  ::execv(video.c_str(), argv);
  std::fprintf(stderr, "crashlab: internal error: cannot run %s: %s\n", video.c_str(),
               std::strerror(errno));
  return crashlab::core::kExitInternalError;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace crashlab::cli;
  if (argc > 1) {
    const CommandInfo* command = FindCommand(argv[1]);
    if (command && command->video) return RunInVideoExecutable(argv);
  }
  crashlab::core::InstallInterruptCleanup();
  // A file-size limit (ulimit -f) makes writes fail (EFBIG), like a full
  // disk, instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app;
  DescribeApp(app);
  for (int i = 0; i < kCommandCount; ++i) {
    const CommandInfo& c = kCommands[i];
    if (c.video) {
      AddSubcommand(app, c.name);  // listed by --help; run by crashlab-video
    } else if (std::string(c.name) == "simulate") {
      AddSimulateCommand(app);
    } else if (std::string(c.name) == "momentum") {
      AddMomentumCommand(app);
    } else if (std::string(c.name) == "fit") {
      AddFitCommand(app);
    }
  }
  return RunApp(app, argc, argv);
}

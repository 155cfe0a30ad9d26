// crashlab: forensic analysis of robot car crashes. See README.md.
//
// This executable runs `simulate` (core and sim: it starts in milliseconds)
// and hands every other command to the executable beside it that holds it:
// crashlab-fit (Ceres) or crashlab-video (OpenCV and FFmpeg, hundreds of
// shared libraries).
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/error.h"

namespace {

// Replaces this process by `executable` (beside this one) with the same
// arguments.
int RunInExecutable(const char* executable, char** argv) {
  std::string self(4096, '\0');
  const ssize_t n = ::readlink("/proc/self/exe", self.data(), self.size() - 1);
  if (n <= 0) {
    std::fprintf(stderr, "crashlab: internal error: cannot find my own executable: %s\n",
                 std::strerror(errno));
    return crashlab::core::kExitInternalError;
  }
  self.resize(static_cast<std::size_t>(n));
  const std::string path = self.substr(0, self.rfind('/') + 1) + executable;
  ::execv(path.c_str(), argv);
  std::fprintf(stderr, "crashlab: internal error: cannot run %s: %s\n", path.c_str(),
               std::strerror(errno));
  return crashlab::core::kExitInternalError;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace crashlab::cli;
  // First thing: an interrupt from now on waits for the cleanup thread
  // (core/interrupt.h), here or in the executable this one becomes (a
  // blocked signal stays blocked, and pending, across execv), instead of
  // killing the process while crashlab-video loads its libraries.
  BlockInterrupts();
  if (argc > 1) {
    const CommandInfo* command = FindCommand(argv[1]);
    if (command && std::string(command->executable) != "crashlab") {
      return RunInExecutable(command->executable, argv);
    }
  }
  PrepareProcess();
  CLI::App app;
  DescribeApp(app);
  for (int i = 0; i < kCommandCount; ++i) {
    // Listed by --help; run by their own executables.
    if (std::string(kCommands[i].name) != "simulate") AddSubcommand(app, kCommands[i].name);
  }
  AddSimulateCommand(app);
  return RunApp(app, argc, argv);
}

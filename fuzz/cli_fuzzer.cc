// libFuzzer: command-line flag sets. The input is split into arguments at
// NUL bytes and parsed by every crashlab command (all flags and validators);
// the commands never run (the app's parse-complete callback, which CLI11 calls
// after every option is processed and before any command's callback, stops
// there). Parsing may reject its input only with CLI11's ParseError or
// core::InputError.
#include <vector>

#include "cli/commands.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crashlab;
  std::vector<std::string> args{"crashlab"};
  std::string current;
  for (size_t i = 0; i < size && args.size() < 64; ++i) {
    if (data[i] == 0) {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(data[i]));
    }
  }
  args.push_back(current);
  CLI::App app;
  cli::DescribeApp(app);
  cli::AddSimulateCommand(app);
  cli::AddRenderCommand(app);
  cli::AddCalibrateCommand(app);
  cli::AddMarkersCommand(app);
  cli::AddTrackCommand(app);
  cli::AddMomentumCommand(app);
  cli::AddFitCommand(app);
  cli::AddReconstructCommand(app);
  cli::AddDemoCommand(app);
  cli::AddHomeworkCommand(app);
  struct Parsed {};
  app.parse_complete_callback([] { throw Parsed{}; });
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const Parsed&) {
  } catch (const CLI::ParseError&) {
  } catch (const core::InputError&) {
  }
  return 0;
}

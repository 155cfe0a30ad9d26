// crashlab markers --out DIR [--vehicles FILE] [--floor-tags CSV] [--charuco SPEC]
//   [--paper a4|letter]
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "pipeline/markers.h"

namespace crashlab::cli {

void AddMarkersCommand(CLI::App& app) {
  struct Args {
    pipeline::MarkersOptions options;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  pipeline::MarkersOptions& o = a->options;
  CLI::App* cmd = AddSubcommand(app, "markers");
  cmd->add_option("--out", o.out, "Output directory")->required();
  cmd->add_option("--vehicles", o.vehicles,
                  "Scenario or vehicles file: its vehicles' ArUco tags, several a sheet");
  cmd->add_option("--tag-side-m", o.tag_side_m,
                  "Side of the vehicles' tags, black border included [m] (the renderer's size)")
      ->capture_default_str()
      ->check(FiniteRange(1e-3, 2.0));
  cmd->add_option("--floor-tags", o.floor_tags, "Floor tags CSV: id,x_m,y_m,side_m[,heading_deg]");
  cmd->add_option("--charuco", o.charuco, "ChArUco board COLSxROWS:SQUARE_M:MARKER_M");
  cmd->add_option("--paper", o.paper,
                  "Paper to print on at 100 %: a4 (210 x 297 mm, the default) or letter "
                  "(215.9 x 279.4 mm); a tag or board too large for it is an error, never shrunk")
      ->capture_default_str()
      ->check(CLI::IsMember({"a4", "letter"}));
  cmd->add_flag("--quiet,-q", a->quiet, "Print nothing on success");
  cmd->callback([a] {
    const pipeline::MarkersOutput output = pipeline::Markers(a->options);
    if (a->quiet) return;
    for (const auto& f : output.files) std::printf("wrote %s\n", f.c_str());
  });
}

}  // namespace crashlab::cli

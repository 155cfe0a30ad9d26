// A consumer of the installed crashlab (tests/install/install_test.cmake):
// loads a scenario, simulates it (crashlab::sim), writes trajectory.csv as
// `crashlab simulate` does, reconstructs the collision from that trajectory
// read back as tracks (crashlab::estimation) and finds where the impact is in
// the default camera's image (crashlab::video). Prints one line each.
//
//   consumer SCENARIO OUT_FOLDER
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/scenario.h"
#include "core/tracks.h"
#include "core/trajectory.h"
#include "estimation/reconstruction.h"
#include "sim/simulation.h"
#include "video/camera.h"

namespace cl = crashlab;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer SCENARIO OUT_FOLDER\n");
    return 2;
  }
  try {
    const cl::core::Scenario scenario = cl::core::LoadScenario(argv[1]);
    const cl::sim::SimResult result = cl::sim::Simulate(scenario);
    std::vector<std::string> names;
    for (const cl::core::VehicleSpec& v : scenario.vehicles) names.push_back(v.name);
    const std::string csv = cl::core::TrajectoryCsv(names, result.trajectory);
    std::ofstream(std::string(argv[2]) + "/trajectory.csv", std::ios::binary) << csv;
    std::printf("scenario %s: %zu vehicles, %zu trajectory rows, %d collision(s)\n",
                scenario.name.c_str(), names.size(), result.trajectory.size(),
                result.summary.collisions);
    if (result.collisions.empty()) return 1;
    const cl::core::ContactEvent& hit = result.collisions.front();
    std::printf("simulated: impact at t = %.3f s, delta-v %s %.3f m/s, %s %.3f m/s\n", hit.t_s,
                names[hit.vehicles[0]].c_str(), hit.delta_v_mps[0], names[hit.vehicles[1]].c_str(),
                hit.delta_v_mps[1]);

    const cl::core::TracksFile tracks = cl::core::ParseTracksCsv(csv, "trajectory.csv");
    const cl::estimation::Reconstruction rec =
        cl::estimation::Reconstruct(tracks, scenario.vehicles, argv[1]);
    if (!rec.impact) return 1;
    std::printf("reconstructed: impact at t = %.3f s, delta-v %s %.3f +- %.3f m/s\n",
                rec.impact->t_s, rec.vehicles[0].name.c_str(), rec.impact->delta_v_mps[0].value,
                rec.impact->delta_v_mps[0].sigma);

    const cl::video::Camera camera;  // straight down from 1 m above the origin
    const cl::video::Point2 px =
        cl::video::ImageFromFloor(camera, {hit.point_m[0], hit.point_m[1]});
    std::printf("impact point (%.3f, %.3f) m is pixel (%.1f, %.1f) of the default camera\n",
                hit.point_m[0], hit.point_m[1], px.x, px.y);
    return 0;
  } catch (const cl::core::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

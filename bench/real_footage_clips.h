// The real clips bench/real_footage runs, and the ways it describes their
// vehicles (its header says what each way is).
#pragma once

#include <string>
#include <vector>

namespace crashlab::bench {

struct Clip {
  std::string name;
  std::string video;                      // relative to the real-footage folder
  std::string trk;                        // "" for a .trz
  std::string trk_unit;                   // the project's length unit when it names none
  std::string vehicles;                   // relative to the project root
  std::vector<std::string> accelerating;  // tracks fitted by a parabola
  std::vector<std::string> swinging;      // tracks whose after-impact phase is left out
  bool has_impact = true;
  // The project's marks lie in another frame than the clip's images (a
  // bundle whose images were resized or cropped after marking): they are
  // mapped onto the images by the affine map that fits them best.
  bool marks_in_other_frame = false;
  // Such marks cannot hold positions to a pixel (docs/tracking.md: a map
  // fitted on one puck's marks misses the other's by 10 px): the clip is held
  // to its identities and its completeness only, 0 swaps and every mark of a
  // whole object tracked (a mark within 25 px, 2.5 times that, of where its
  // object meets the picture's edge counts as cut); its RMSE is printed.
  bool identity_only = false;
  // The ways whose limits the exit code holds to ("*": all); the others are
  // printed (docs/tracking.md says why each is not held yet).
  std::vector<std::string> asserted = {"*"};
};

inline const std::vector<Clip> kClips = {
    {"pucks_collide",
     "pucks_collide/videos/PucksCollide.mp4",
     "pucks_collide/PucksCollide.trk",
     "cm",
     "datasets/vehicles/pucks.yaml",
     {},
     {},
     true},
    {"two_carts",
     "two_carts/videos/two-carts_two-carts.mp4",
     "two_carts/two-carts_two-carts.trk",
     "",
     "datasets/vehicles/carts.yaml",
     {"cart 1"},
     {},
     false,
     false,
     false,
     {"*"}},
    {"collision_tethered",
     "collision_tethered/collision_tethered.trz",
     "",
     "",
     "datasets/vehicles/tethered-pucks.yaml",
     {},
     {"mass B"},
     true,
     false,
     false,
     {"*"}},
    {"elastic_inelastic",
     "collision_elastic_inelastic/collision_elastic_inelastic.trz",
     "",
     "",
     "datasets/vehicles/elastic-pucks.yaml",
     {},
     {},
     true,
     true,
     true,
     {"as written"}},
};

// One way of describing a clip's vehicles (see the header).
struct Way {
  std::string name;
  bool rename = false;
  double size_factor = 1.0;
  bool wrong_colour = false;
  bool no_colour = false;
  bool first_plain = false;
};

inline const std::vector<Way> kWays = {{"as written"},
                                       {"renamed", true},
                                       {"size x0.85", true, 0.85},
                                       {"size x1.15", true, 1.15},
                                       {"wrong colour", true, 1.0, true},
                                       {"no colour", true, 1.0, false, true},
                                       {"one plain", true, 1.0, false, false, true}};

}  // namespace crashlab::bench

// The homework spec and the roster (docs/homework.md), as homework make reads them.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "homework/key.h"

namespace crashlab::homework {

struct Vary {
  std::string field;  // "car1.mass_kg", "red.start.speed_mps", "collision.restitution", ...
  double min = 0.0, max = 0.0, step = 0.0;
  int line = 0;
};

struct Spec {
  std::string source;
  std::string name, title;
  unsigned long long seed = 0;
  std::string base;                  // "momentum", "scenario", "clip"
  std::string base_file;             // the momentum problem or the scenario (resolved path)
  std::string footage = "none";      // scenario: "none" or "render"
  std::string clip_video, clip_trk;  // clip: resolved paths
  ClipInfo clip;
  std::vector<Vary> vary;
  std::vector<Question> questions;
};

// Throws core::InputError naming the spec, line and field.
Spec LoadSpec(const std::string& path);

struct Student {
  std::string id, name, email, section;
  int line = 0;
};
// roster.csv: a `student` column of ids ([A-Za-z0-9._-], 1-64 characters,
// not starting with a dot, unique), optional `name`, `email`, `section`.
// Throws core::InputError naming the file, line and column.
std::vector<Student> LoadRoster(const std::string& path);

}  // namespace crashlab::homework

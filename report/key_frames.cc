// Which frames of the footage the report shows, and the marks on them
// (report/report.h, PlanKeyFrames).
#include <algorithm>
#include <cmath>

#include "report/report.h"
#include "report/sections.h"

namespace crashlab::report {
namespace {

// The frame of `paths` nearest `t_s` (any vehicle's row), or -1.
int FrameNearest(const std::vector<VehiclePath>& paths, double t_s) {
  int best = -1;
  double best_dt = INFINITY;
  for (const VehiclePath& p : paths) {
    for (std::size_t i = 0; i < p.t_s.size(); ++i) {
      const double dt = std::abs(p.t_s[i] - t_s);
      if (p.frame[i] >= 0 && dt < best_dt) {
        best_dt = dt;
        best = p.frame[i];
      }
    }
  }
  return best;
}

KeyFramePlan PlanFrame(const Folder& f, int frame, const std::string& what) {
  KeyFramePlan k;
  k.frame_index = frame;
  for (const VehiclePath& p : f.tracked) {
    FrameMark m;
    m.label = p.name;
    const auto rgb = f.Rgb(p.name);
    std::copy(rgb.begin(), rgb.end(), m.rgb);
    bool seen = false;
    for (std::size_t i = 0; i < p.t_s.size() && p.frame[i] <= frame; ++i) {
      if (!std::isfinite(p.u_px[i]) || !std::isfinite(p.v_px[i])) continue;
      m.trail_px.push_back({p.u_px[i], p.v_px[i]});
      if (p.frame[i] == frame) {
        m.u_px = p.u_px[i];
        m.v_px = p.v_px[i];
        k.t_s = p.t_s[i];
        seen = true;
      }
    }
    if (seen) k.marks.push_back(m);
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "frame %d (t = %.3f s): %s", frame, k.t_s, what.c_str());
  k.caption = buf;
  k.source = "tracks.csv, frame " + std::to_string(frame) +
             ": u_px, v_px of each vehicle (the trail: every earlier frame's)";
  return k;
}

}  // namespace

std::optional<FootagePlan> PlanKeyFrames(const FolderContents& contents) {
  if (!contents.files.count("tracks.json") || !contents.files.count("tracks.csv")) {
    return std::nullopt;
  }
  const JsonNode provenance = JsonNode::Parse(contents.files.at("tracks.json"), "tracks.json");
  if (!provenance.Has("clip")) return std::nullopt;
  Folder f;
  f.tracked = PathsOf(CsvTable::Parse(contents.files.at("tracks.csv"), "tracks.csv"));
  for (const VehiclePath& p : f.tracked) f.names.push_back(p.name);
  int first = -1, last = -1;
  for (const VehiclePath& p : f.tracked) {
    for (int fr : p.frame) {
      if (fr < 0) continue;
      first = first < 0 ? fr : std::min(first, fr);
      last = std::max(last, fr);
    }
  }
  if (first < 0) return std::nullopt;  // no frame column: nothing to match the footage with
  FootagePlan plan;
  plan.clip = provenance["clip"].String();
  plan.image_sequence = provenance.Has("image_sequence") && provenance["image_sequence"].Bool();
  plan.frames.push_back(PlanFrame(f, first, "the first frame"));
  const auto rec = contents.files.find("reconstruction.json");
  if (rec != contents.files.end()) {
    const JsonNode r = JsonNode::Parse(rec->second, "reconstruction.json");
    if (r.Has("impact")) {
      const int impact = FrameNearest(f.tracked, r["impact"]["t_s"].Number());
      if (impact > first && impact < last) {
        plan.frames.push_back(PlanFrame(f, impact,
                                        "the impact (reconstruction.json \xE2\x86\x92 "
                                        "impact.t_s)"));
      }
    }
  }
  if (last > first) plan.frames.push_back(PlanFrame(f, last, "the last frame"));
  return plan;
}

}  // namespace crashlab::report

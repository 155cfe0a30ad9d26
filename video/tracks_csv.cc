// tracks.csv (TracksCsv) and the names of the track qualities it writes.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/csv.h"
#include "core/error.h"
#include "core/units.h"
#include "video/tracker.h"

namespace crashlab::video {

const char* TrackQualityName(TrackQuality quality) {
  switch (quality) {
    case TrackQuality::kOk:
      return "ok";
    case TrackQuality::kBorder:
      return "border";
    case TrackQuality::kMerged:
      return "merged";
    case TrackQuality::kGap:
      return "gap";
    case TrackQuality::kTruncated:
      return "truncated";
  }
  return "?";
}

std::string TracksCsv(const std::vector<std::string>& vehicle_names, const TrackResult& result) {
  std::string out = "t_s,frame,vehicle,x_m,y_m,heading_deg,heading_source,u_px,v_px,quality\n";
  char buf[256];
  // The names as CSV fields (quoted where needed, guarded against formulas).
  std::vector<std::string> names;
  for (const std::string& n : vehicle_names) names.push_back(core::CsvField(n));
  for (const Detection& p : result.points) {
    CRASHLAB_CHECK(p.vehicle >= 0 && p.vehicle < static_cast<int>(vehicle_names.size()),
                   "vehicle index");
    std::string t =
        std::isfinite(p.t_s) ? (std::snprintf(buf, sizeof buf, "%.6f", p.t_s), buf) : "";
    out += t;
    std::snprintf(buf, sizeof buf, ",%d,", p.frame);
    out += buf;
    out += names[p.vehicle];
    if (p.floor_m) {
      std::snprintf(buf, sizeof buf, ",%.6f,%.6f", p.floor_m->x, p.floor_m->y);
      out += buf;
    } else {
      out += ",,";
    }
    if (p.heading_rad) {
      std::snprintf(buf, sizeof buf, ",%.3f,%s", core::DegFromRad(*p.heading_rad),
                    p.heading_from_travel ? "travel" : "axis");
      out += buf;
    } else {
      out += ",,";
    }
    if (p.found()) {
      std::snprintf(buf, sizeof buf, ",%.3f,%.3f", p.u_px, p.v_px);
      out += buf;
    } else {
      out += ",,";
    }
    out += ",";
    out += TrackQualityName(p.quality);
    out += "\n";
  }
  return out;
}

}  // namespace crashlab::video

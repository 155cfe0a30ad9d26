// The answer of an identify folder in a sentence, and its floor plan: the
// lamps, the track and each hypothesis' predicted path (report/sections.h).
#include <optional>

#include "report/hypothesis_paths.h"
#include "report/sections.h"

namespace crashlab::report {
namespace {

std::string Rms(const JsonNode& h) { return FormatLength(h["rms_residual_m"].Number()); }

// A vehicle's name opening a sentence: "Robot runs love".
std::string Opening(std::string name) {
  if (!name.empty() && name[0] >= 'a' && name[0] <= 'z') name[0] = static_cast<char>(name[0] - 32);
  return name;
}

}  // namespace

void IdentifyAnswer(const JsonNode& v, HtmlPage& page) {
  const JsonNode ranking = v["ranking"];
  if (ranking.Size() == 0) return;
  const std::string name = v["name"].String(), opening = Opening(name);
  const JsonNode best = ranking.At(0);
  if (!best["fitted"].Bool()) {
    page.Lead("No hypothesis could be fitted to " + name + "'s track.");
    return;
  }
  const JsonNode ties = v["ties"];
  if (ties.Size() > 0) {
    std::string each;
    for (std::size_t k = 0; k < ranking.Size(); ++k) {
      const JsonNode h = ranking.At(k);
      for (std::size_t t = 0; t < ties.Size(); ++t) {
        if (ties.At(t).String() != h["controller"].String()) continue;
        each += (each.empty() ? "" : ", ") + h["controller"].String() + " to " + Rms(h);
      }
    }
    page.Lead(opening +
              "'s track does not tell its program: the predictions match it equally (rms " + each +
              ").");
    return;
  }
  // The nearest rival: the next fitted story other than the general map.
  std::optional<JsonNode> rival;
  for (std::size_t k = 1; k < ranking.Size() && !rival; ++k) {
    const JsonNode h = ranking.At(k);
    if (h["fitted"].Bool() && h["kind"].String() != "custom") rival = h;
  }
  const std::string label = best["controller"].String();
  const double weight = best["weight"].Number();
  std::string text;
  if (best["kind"].String() == "custom") {
    text = opening + " runs none of the named programs: the general map (" + label +
           ") matches its track to " + Rms(best) + " (rms)";
    if (rival) text += "; the best named one, " + (*rival)["controller"].String() + ", misses";
  } else {
    text = opening + (weight < 0.9 ? " most likely runs " : " runs ") + label +
           (weight < 0.9 ? " (weight " + FormatNumber(weight, 2) + ")" : "") +
           ": its track matches " + label + "'s prediction to " + Rms(best) + " (rms)";
    if (rival) text += "; the next best, " + (*rival)["controller"].String() + ", misses";
  }
  if (rival) text += " it by " + Rms(*rival);
  page.Lead(text + ".");
}

void IdentifyFigure(const Folder& f, const JsonNode& v, HtmlPage& page) {
  HypothesisFigure figure;
  const std::string name = v["name"].String();
  figure.title = name + ": the track observed and each hypothesis' prediction, fitted";
  std::string source;
  if (f.identify->Has("lights")) {
    const JsonNode lights = (*f.identify)["lights"];
    for (std::size_t i = 0; i < lights.Size(); ++i) {
      figure.lamps.push_back({lights.At(i)["x_m"].Number(), lights.At(i)["y_m"].Number()});
    }
    source = lights.Source();
  }
  const JsonNode ranking = v["ranking"];
  for (std::size_t k = 0; k < ranking.Size(); ++k) {
    const JsonNode h = ranking.At(k);
    if (!h.Has("path")) continue;
    const JsonNode x = h["path"]["x_m"], y = h["path"]["y_m"];
    HypothesisPath path;
    path.label = h["controller"].String();
    path.tooltip = h["path"].Source();
    for (std::size_t i = 0; i < x.Size() && i < y.Size(); ++i) {
      path.points.push_back({x.At(i).Number(), y.At(i).Number()});
    }
    figure.paths.push_back(std::move(path));
  }
  if (figure.lamps.empty() && figure.paths.empty()) return;
  if (!figure.paths.empty()) {
    source += (source.empty() ? "" : "; ") + ranking.Source() + "[*].path";
  }
  for (const VehiclePath& p : f.tracked) {
    if (p.name != name) continue;
    figure.observed = FloorPoints(p);
    figure.observed_tooltip = "tracks.csv: x_m, y_m of " + name;
    source += "; tracks.csv (x_m, y_m of " + name + ")";
  }
  if (!figure.observed.empty()) figure.start = figure.observed.front();
  page.Svg(HypothesisPathsSvg(figure));
  page.Source(source);
}

}  // namespace crashlab::report

// The bench's charts: the model tiers' and the cloud tiers' cost against error, as SVG
// (`aoas bench --plot`).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "sky_bench/bench.h"

namespace sky {

namespace {

// A log-log chart's frame, as both bench charts draw it: the SVG header and title, a grid line
// and label at every decade of x (lx0..lx1) and of the error (ly0..ly1, in per cent; the lowest
// marked "<= " when it is a floor the points are clamped to), and the axis titles.
void writeLogChartFrame(std::ostringstream& o, double W, double H, double left, double right, double top, double bottom,
                        double lx0, double lx1, double ly0, double ly1, const std::function<double(double)>& px,
                        const std::function<double(double)>& py, const char* title, const char* xTitle, const char* yTitle,
                        bool floorMarked) {
  char b[512];
  std::snprintf(b, sizeof b,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
                "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
                W, H, W, H);
  o << b << "<title>" << title << "</title>\n";
  for (double d = lx0; d <= lx1; ++d) {
    std::snprintf(b, sizeof b,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%.1f\" "
                  "text-anchor=\"middle\">%g</text>\n",
                  px(std::pow(10, d)), top, px(std::pow(10, d)), H - bottom, px(std::pow(10, d)), H - bottom + 16,
                  std::pow(10, d));
    o << b;
  }
  for (double d = ly0; d <= ly1; ++d) {
    std::snprintf(b, sizeof b,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/><text x=\"%.1f\" y=\"%.1f\" "
                  "text-anchor=\"end\">%s%g%%</text>\n",
                  left, py(std::pow(10, d)), W - right, py(std::pow(10, d)), left - 6, py(std::pow(10, d)) + 4,
                  floorMarked && d == ly0 ? "≤ " : "", std::pow(10, d));
    o << b;
  }
  std::snprintf(b, sizeof b,
                "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%s</text>\n"
                "<text x=\"16\" y=\"%.1f\" text-anchor=\"middle\" transform=\"rotate(-90 16 %.1f)\">%s</text>\n",
                left + (W - left - right) / 2, H - 16, xTitle, top + (H - top - bottom) / 2, top + (H - top - bottom) / 2,
                yTitle);
  o << b;
}

}  // namespace

std::string cloudTierPlotSvg(const std::vector<CloudTierBenchRow>& allRows) {
  // The tiers only (the rows without the layer's shadow measure the shadow, not a tier).
  std::vector<CloudTierBenchRow> rows;
  for (const CloudTierBenchRow& r : allRows)
    if (!r.withoutShadows) rows.push_back(r);
  const double W = 820, H = 520, left = 90, right = 300, top = 30, bottom = 60;
  const double floorPercent = 0.01;  // full itself, drawn on the error axis' floor
  auto errorOf = [&](const CloudTierBenchRow& r) { return std::max(100.0 * r.luminance.rms, floorPercent); };
  double x0 = 1e300, x1 = 0, y1 = 1.0;
  for (const CloudTierBenchRow& r : rows) {
    if (!(r.ns > 0)) continue;
    x0 = std::min(x0, r.ns);
    x1 = std::max(x1, r.ns);
    y1 = std::max(y1, errorOf(r));
  }
  if (!(x1 > 0)) x0 = 1, x1 = 10;
  const double lx0 = std::floor(std::log10(x0)), lx1 = std::ceil(std::log10(x1));
  const double ly0 = std::log10(floorPercent), ly1 = std::ceil(std::log10(y1));
  auto px = [&](double ns) { return left + (std::log10(ns) - lx0) / std::max(lx1 - lx0, 1.0) * (W - left - right); };
  auto py = [&](double e) { return top + (ly1 - std::log10(e)) / std::max(ly1 - ly0, 1.0) * (H - top - bottom); };
  const char* colours[] = {"#7570b3", "#1b9e77", "#d95f02"};  // full, balanced, fast
  std::ostringstream o;
  char b[512];
  writeLogChartFrame(o, W, H, left, right, top, bottom, lx0, lx1, ly0, ly1, px, py,
                     "aoas bench: the cloud tiers, CPU cost per direction against the luminance error versus full",
                     "CPU ns per direction through the layer (one thread, log)",
                     "luminance RMS error vs full (log; full on the floor)", true);
  // One polyline per sky through its three tiers.
  std::vector<std::string> skies;
  for (const CloudTierBenchRow& r : rows)
    if (std::find(skies.begin(), skies.end(), r.sky) == skies.end()) skies.push_back(r.sky);
  for (const std::string& sky : skies) {
    std::string points;
    for (const CloudTierBenchRow& r : rows)
      if (r.sky == sky && r.ns > 0) {
        std::snprintf(b, sizeof b, "%s%.1f,%.1f", points.empty() ? "" : " ", px(r.ns), py(errorOf(r)));
        points += b;
      }
    o << "<polyline fill=\"none\" stroke=\"#bbb\" points=\"" << points << "\"><title>" << sky << "</title></polyline>\n";
  }
  for (const CloudTierBenchRow& r : rows) {
    if (!(r.ns > 0)) continue;
    std::snprintf(b, sizeof b,
                  "<circle class=\"point\" cx=\"%.1f\" cy=\"%.1f\" r=\"%d\" %s%s><title>%s, %s: %.0f ns, %.3g%% "
                  "RMS, %.3g%% p99%s</title></circle>\n",
                  px(r.ns), py(errorOf(r)), r.autoChoice ? 7 : 4,
                  (r.noise == CloudNoise::Baked ? std::string("fill=\"#fff\" stroke=\"") + colours[int(r.tier) % 3] +
                                                      "\" stroke-width=\"2\""
                                                : std::string("fill=\"") + colours[int(r.tier) % 3] + "\"")
                      .c_str(),
                  r.autoChoice ? " stroke=\"#000\" stroke-width=\"1.5\"" : "", r.sky.c_str(), toString(r.tier), r.ns,
                  100 * r.luminance.rms, 100 * r.luminance.p99, r.autoChoice ? " (auto's choice)" : "");
    o << b;
  }
  double ly = top + 10;
  for (CloudTier t : {CloudTier::Full, CloudTier::Balanced, CloudTier::Fast}) {
    std::snprintf(b, sizeof b, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"%s\"/><text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                  W - right + 20, ly, colours[int(t)], W - right + 32, ly + 4, toString(t));
    o << b;
    ly += 18;
  }
  std::snprintf(b, sizeof b,
                "<text x=\"%.1f\" y=\"%.1f\">large, outlined: auto's choice</text>\n<text x=\"%.1f\" y=\"%.1f\">grey "
                "lines: one sky's tiers (%zu skies)</text>\n<text x=\"%.1f\" y=\"%.1f\">hollow: baked noise</text>\n",
                W - right + 14, ly + 4, W - right + 14, ly + 22, skies.size(), W - right + 14, ly + 40);
  o << b << "</svg>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------------
// The chart.

namespace {

double rowError(const BenchRow& r) { return std::max(r.skyError.rms, r.horizonError.rms); }

const char* tierColour(ModelTier t) {
  switch (t) {
    case ModelTier::ONeil: return "#d95f02";
    case ModelTier::Lut: return "#1b9e77";
    case ModelTier::Integrated: return "#7570b3";
    default: return "#666666";
  }
}

// The lut tier read from its view table gets its own colour: it is another trade.
constexpr const char* kViewTableColour = "#e7298a";
const char* rowColour(const BenchRow& r) {
  return r.config.tier == ModelTier::Lut && r.config.viewTableWidth > 0 ? kViewTableColour : tierColour(r.config.tier);
}

}  // namespace

std::string benchPlotSvg(const BenchReport& report) {
  const double W = 820, H = 520, left = 90, right = 250, top = 30, bottom = 60;
  std::vector<const BenchRow*> rows;
  for (const BenchRow& r : report.rows)
    if (r.nsPerDirection > 0 && std::isfinite(rowError(r))) rows.push_back(&r);
  double x0 = 1e300, x1 = 0, y0 = 1e300, y1 = 0;
  for (const BenchRow* r : rows) {
    x0 = std::min(x0, r->nsPerDirection);
    x1 = std::max(x1, r->nsPerDirection);
    const double e = std::max(100.0 * rowError(*r), 1e-3);
    y0 = std::min(y0, e);
    y1 = std::max(y1, e);
  }
  if (rows.empty()) x0 = 1, x1 = 10, y0 = 0.01, y1 = 1;
  const double lx0 = std::floor(std::log10(x0)), lx1 = std::ceil(std::log10(x1));
  const double ly0 = std::floor(std::log10(y0)), ly1 = std::ceil(std::log10(y1));
  auto px = [&](double ns) { return left + (std::log10(ns) - lx0) / std::max(lx1 - lx0, 1.0) * (W - left - right); };
  auto py = [&](double e) {
    return top + (ly1 - std::log10(std::max(e, 1e-3))) / std::max(ly1 - ly0, 1.0) * (H - top - bottom);
  };
  std::ostringstream o;
  char b[512];
  writeLogChartFrame(o, W, H, left, right, top, bottom, lx0, lx1, ly0, ly1, px, py,
                     "aoas bench: CPU cost per direction against RMS error versus the reference",
                     "CPU ns per direction (one thread, log)",
                     "RMS error vs reference (larger of sky and ±5° band, log)", false);
  // The Pareto front: sorted by cost, each point more exact than every cheaper one.
  std::vector<const BenchRow*> sorted = rows;
  std::sort(sorted.begin(), sorted.end(),
            [](const BenchRow* a, const BenchRow* c) { return a->nsPerDirection < c->nsPerDirection; });
  std::string front;
  double best = 1e300;
  for (const BenchRow* r : sorted)
    if (rowError(*r) < best) {
      best = rowError(*r);
      std::snprintf(b, sizeof b, "%s%.1f,%.1f", front.empty() ? "" : " ", px(r->nsPerDirection), py(100 * best));
      front += b;
    }
  o << "<polyline class=\"pareto\" fill=\"none\" stroke=\"#222\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\" points=\""
    << front << "\"/>\n";
  std::vector<std::string> skies;
  for (const BenchRow* r : rows)
    if (std::find(skies.begin(), skies.end(), r->sky) == skies.end()) skies.push_back(r->sky);
  for (const BenchRow* r : rows) {
    const int shape = int(std::find(skies.begin(), skies.end(), r->sky) - skies.begin());
    const double x = px(r->nsPerDirection), y = py(100 * rowError(*r));
    std::string title = r->sky + ", " + toString(r->config.tier) + " " + std::to_string(r->config.viewSamples);
    if (r->config.tier == ModelTier::Integrated) title += "x" + std::to_string(r->config.lightSamples);
    if (r->config.viewTableWidth > 0)
      title += ", view table " + std::to_string(r->config.viewTableWidth) + "x" + std::to_string(r->config.viewTableHeight);
    if (r->config.transmittanceWidth > 0)
      title += ", T " + std::to_string(r->config.transmittanceWidth) + "x" + std::to_string(r->config.transmittanceHeight);
    std::snprintf(b, sizeof b, "%.0f ns, %.3g%%", r->nsPerDirection, 100 * rowError(*r));
    title += std::string(": ") + b;
    if (shape % 2 == 0)
      std::snprintf(b, sizeof b, "<circle class=\"point\" cx=\"%.1f\" cy=\"%.1f\" r=\"%d\" fill=\"%s\"%s>", x, y,
                    r->isDefault ? 6 : 4, rowColour(*r), shape == 2 ? " fill-opacity=\"0.5\"" : "");
    else
      std::snprintf(b, sizeof b, "<rect class=\"point\" x=\"%.1f\" y=\"%.1f\" width=\"%d\" height=\"%d\" fill=\"%s\"%s>",
                    x - (r->isDefault ? 6 : 4), y - (r->isDefault ? 6 : 4), r->isDefault ? 12 : 8, r->isDefault ? 12 : 8,
                    rowColour(*r), shape == 3 ? " fill-opacity=\"0.5\"" : "");
    o << b << "<title>" << title << "</title></" << (shape % 2 == 0 ? "circle" : "rect") << ">\n";
  }
  // Legend.
  double ly = top + 10;
  for (ModelTier t : {ModelTier::ONeil, ModelTier::Lut, ModelTier::Integrated}) {
    std::snprintf(b, sizeof b, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"%s\"/><text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                  W - right + 20, ly, tierColour(t), W - right + 32, ly + 4, toString(t));
    o << b;
    ly += 18;
  }
  std::snprintf(b, sizeof b, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"%s\"/><text x=\"%.1f\" y=\"%.1f\">lut, view table</text>\n",
                W - right + 20, ly, kViewTableColour, W - right + 32, ly + 4);
  o << b;
  ly += 18;
  for (size_t i = 0; i < skies.size(); ++i) {
    const char* mark = i % 2 == 0 ? (i == 2 ? "○ (faint)" : "○") : (i == 3 ? "□ (faint)" : "□");
    std::snprintf(b, sizeof b, "<text x=\"%.1f\" y=\"%.1f\">%s %s</text>\n", W - right + 14, ly + 4, mark,
                  skies[i].c_str());
    o << b;
    ly += 18;
  }
  std::snprintf(b, sizeof b,
                "<text x=\"%.1f\" y=\"%.1f\">large: the tier's default</text>\n<text x=\"%.1f\" y=\"%.1f\">dashed: "
                "Pareto front</text>\n",
                W - right + 14, ly + 4, W - right + 14, ly + 22);
  o << b << "</svg>\n";
  return o.str();
}

}  // namespace sky

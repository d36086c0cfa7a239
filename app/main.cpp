// aoas: the command line of AOAS Sky Studio. Each subcommand parses its arguments, calls
// a library function and reports; errors go to stderr as one line and exit non-zero.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "aoas_sky_params_fields.h"
#include "editor/editor_app.h"
#include "sky_core/auto_tier.h"
#include "sky_bench/bench.h"
#include "sky_core/camera.h"
#include "sky_core/evaluator.h"
#include "sky_core/path_tracer.h"
#include "sky_core/style_json.h"
#include "sky_bench/export_bench.h"
#include "sky_export/exporter.h"
#include "sky_export/image_io.h"
#include "sky_export/renderer.h"

#include <unistd.h>

namespace {

// Thrown for a user-facing error; main prints "aoas: <message>" and exits 1.
struct CommandError {
  std::string message;
};

sky::Style loadStyleOrDefault(const std::string& path) {
  if (path.empty()) return sky::defaultStyle();
  sky::StyleLoadResult result = sky::loadStyleFile(path);
  for (const auto& w : result.warnings) std::cerr << "aoas: warning: " << w << "\n";
  if (!result.ok()) {
    std::string all;
    for (const auto& e : result.errors) all += (all.empty() ? "" : "\n") + e;
    throw CommandError{all};
  }
  return *result.style;
}

std::optional<sky::ModelTier> tierOption(const std::string& name) {
  if (name.empty()) return std::nullopt;
  auto tier = sky::parseModelTier(name);
  if (!tier) throw CommandError{"--model: expected oneil, lut, integrated, auto or reference, got \"" + name + "\""};
  return tier;
}

glm::dvec3 parseDirection(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    try {
      size_t used = 0;
      const double x = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(x)) throw std::invalid_argument("bad");
      v.push_back(x);
    } catch (const std::exception&) {
      throw CommandError{"--dir: expected three finite numbers x,y,z, got \"" + text + "\""};
    }
  }
  if (v.size() != 3) throw CommandError{"--dir: expected three numbers x,y,z, got \"" + text + "\""};
  const glm::dvec3 d(v[0], v[1], v[2]);
  if (!(glm::length(d) > 0.0)) throw CommandError{"--dir: the direction \"" + text + "\" has zero length"};
  return glm::normalize(d);
}

std::string formatNumber(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// ----------------------------------------------------------------------------------------

struct RenderArgs {
  std::string style;
  std::string output = "aoas-render.png";
  std::string size = "1280x720";
  double yaw = 0.0, pitch = 10.0, fov = 70.0;
  std::string model;
  std::string backend = "cpu";
  unsigned threads = 0;
};

std::unique_ptr<sky::SkyRenderer> makeRenderer(const sky::Style& style, const std::string& backend,
                                               std::optional<sky::ModelTier> tier, unsigned threads) {
  if (backend != "gpu" && backend != "cpu")
    throw CommandError{"--backend: expected gpu or cpu, got \"" + backend + "\""};
  if (backend == "gpu") {
    std::string why;
    if (auto gpu = sky::makeGpuRenderer(style, tier, &why)) return gpu;
    std::cerr << "aoas: warning: no GPU renderer (" << why << "); rendering on the CPU instead\n";
  }
  return sky::makeCpuRenderer(style, tier, threads);
}

int runRender(const RenderArgs& a) {
  sky::Style style = loadStyleOrDefault(a.style);
  int width = 0, height = 0;
  char x = 0;
  std::istringstream sizeStream(a.size);
  if (!(sizeStream >> width >> x >> height) || x != 'x' || !sizeStream.eof() || width < 1 || height < 1 ||
      width > 16384 || height > 16384)
    throw CommandError{"--size: expected WIDTHxHEIGHT with each in [1, 16384], got \"" + a.size + "\""};
  if (!(a.fov > 0.0 && a.fov < 180.0)) throw CommandError{"--fov: expected degrees in (0, 180), got " + formatNumber(a.fov)};
  if (!std::isfinite(a.yaw) || !(a.pitch >= -90.0 && a.pitch <= 90.0))
    throw CommandError{"--pitch: expected degrees in [-90, 90], got " + formatNumber(a.pitch)};
  sky::Camera camera{a.yaw, a.pitch, a.fov};
  auto renderer = makeRenderer(style, a.backend, tierOption(a.model), a.threads);
  sky::RgbImage image = renderer->renderView(sky::cameraBasis(camera, width, height), width, height);
  sky::ImageWriteOptions options;
  options.tonemap = style.tonemap;
  options.styleJson = sky::serializeStyle(style);
  const std::string error = sky::writeImage(a.output, image, options);
  if (!error.empty()) throw CommandError{error};
  std::cout << a.output << "\n";
  return 0;
}

struct SampleArgs {
  std::string style;
  std::string model;
  std::string backend = "cpu";
  std::vector<std::string> dirs;
  std::string orders;  // with --model reference: "all" or N, the path tracer
  int paths = 4096;
  std::uint64_t seed = 1;
  double guide = sky::PathTracerOptions{}.guideFraction;
};

// The model is finite on every style the loader accepts (tests/test_property.cpp); a value
// that is not would be a bug, reported as one instead of printed as something that is not JSON.
void requireFinite(const glm::dvec3& v, const glm::dvec3& direction) {
  if (std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) return;
  throw std::runtime_error("non-finite radiance [" + formatNumber(v.x) + ", " + formatNumber(v.y) + ", " + formatNumber(v.z) +
                           "] along " + formatNumber(direction.x) + "," + formatNumber(direction.y) + "," +
                           formatNumber(direction.z) + " (a bug: please report it with the style)");
}

int runSample(const SampleArgs& a) {
  sky::Style style = loadStyleOrDefault(a.style);
  std::vector<glm::dvec3> dirs;
  for (const auto& d : a.dirs) dirs.push_back(parseDirection(d));
  if (!a.orders.empty()) {
    // The multiple-scattering reference: a path tracer (sky_core/path_tracer.h), in double.
    if (a.model != "reference") throw CommandError{"--orders " + a.orders + ": needs --model reference"};
    sky::PathTracerOptions o;
    o.paths = a.paths;
    o.seed = a.seed;
    if (a.orders != "all") {
      char* end = nullptr;
      const long n = std::strtol(a.orders.c_str(), &end, 10);
      if (!end || *end || n < 1 || n > 1000) throw CommandError{"--orders " + a.orders + ": expected all or 1 to 1000"};
      o.maxOrder = int(n);
    }
    const sky::dbl::SkyParams p = sky::SkyEvaluator(sky::resolveAutoStyle(style, sky::ModelTier::Reference)).params();
    // A cloud layer is traced as a medium; clouds painted on the dome are no volume to trace.
    const sky::dbl::PatternParams clouds = sky::makePatternParams(style);
    if (sky::cloudsEnabled(style)) {
      if (style.clouds.projection != sky::CloudProjection::Layer)
        throw CommandError{"--orders: the path tracer traces a cloud layer (clouds.projection \"layer\"); this style's "
                           "clouds are painted on the dome"};
      o.clouds = &clouds;
    }
    o.guideFraction = a.guide;
    const sky::PathGuide guide = sky::buildPathGuide(p);
    o.guide = &guide;
    std::ostringstream out;
    out << "[";
    for (size_t i = 0; i < dirs.size(); ++i) {
      const sky::PathTracedRadiance r = sky::pathTraceRadiance(p, dirs[i], {0.0, 1.0, 0.0}, o);
      requireFinite(r.mean, dirs[i]);
      requireFinite(r.standardError, dirs[i]);
      out << (i ? ",\n " : "") << "{\"radiance\": [" << formatNumber(r.mean.x) << ", " << formatNumber(r.mean.y)
          << ", " << formatNumber(r.mean.z) << "], \"standardError\": [" << formatNumber(r.standardError.x) << ", "
          << formatNumber(r.standardError.y) << ", " << formatNumber(r.standardError.z) << "], \"paths\": " << r.paths
          << "}";
    }
    std::cout << out.str() << "]\n";
    return 0;
  }
  auto renderer = makeRenderer(style, a.backend, tierOption(a.model), 0);
  // Printed only once every value is known finite: the output is JSON or nothing.
  std::ostringstream out;
  out << "[";
  for (size_t i = 0; i < dirs.size(); ++i) {
    // A 1x1 view whose only texel centre looks exactly along the direction.
    const sky::RgbImage texel = renderer->renderView({dirs[i], glm::dvec3(0.0), glm::dvec3(0.0)}, 1, 1);
    const glm::dvec3 L(texel.pixels[0], texel.pixels[1], texel.pixels[2]);
    requireFinite(L, dirs[i]);
    out << (i ? ",\n " : "") << "[" << formatNumber(L.x) << ", " << formatNumber(L.y) << ", " << formatNumber(L.z) << "]";
  }
  std::cout << out.str() << "]\n";
  return 0;
}

struct ParamsArgs {
  std::string style;
  std::string model;
};

// The shader parameters the GPU renderer uploads for a style (sky_types.glsl's SkyParams and
// pattern_types.glsl's PatternParams, in float as uploaded), as JSON: the three.js runtime's
// tests compare its own packing with it field by field.
int runParams(const ParamsArgs& a) {
  const sky::Style style = loadStyleOrDefault(a.style);
  const sky::SkyEvaluator sky(sky::resolveAutoStyle(style, tierOption(a.model)), {.tier = std::nullopt, .cpuTables = false});
  const sky::gpu::SkyParams& p = sky.floatParams();
  auto v3 = [](const glm::vec3& v) { return nlohmann::ordered_json::array({v.x, v.y, v.z}); };
  auto v4 = [](const glm::vec4& v) { return nlohmann::ordered_json::array({v.x, v.y, v.z, v.w}); };
  nlohmann::ordered_json out;
  out["tier"] = sky::toString(sky.tier());
  // Under auto, what the rule chose and on what predictions (the runtime runs the same rule).
  if (tierOption(a.model).value_or(style.render.model) == sky::ModelTier::Auto) {
    const sky::AutoChoice c = sky::chooseAutoTier(style);
    out["auto"] = {{"tier", sky::toString(c.tier)}, {"viewSamples", c.viewSamples},
                   {"predictedErrorPercent", c.predictedErrorPercent},
                   {"oneilPredictedPercent", c.oneilPredictedPercent}, {"reason", c.reason}};
  }
  if (style.render.cloudTier == sky::CloudTier::Auto) {
    const sky::CloudAutoChoice c = sky::chooseAutoCloudTier(style);
    out["cloudAuto"] = {{"tier", sky::toString(c.tier)}, {"measuredErrorPercent", c.measuredErrorPercent},
                        {"balancedPercent", c.balancedPercent}, {"fastPercent", c.fastPercent}, {"reason", c.reason}};
  }
  // Every field of SkyParams, in the struct's order (AOAS_SKY_PARAMS_FIELDS, its own list).
  const auto json = [&](const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, glm::vec3>) return v3(v);
    else return nlohmann::ordered_json(v);
  };
  out["sky"] = nlohmann::ordered_json::object();
#define AOAS_PRINT_FIELD(type, name) out["sky"][#name] = json(p.name);
  AOAS_SKY_PARAMS_FIELDS(AOAS_PRINT_FIELD)
#undef AOAS_PRINT_FIELD
  if (const sky::gpu::PatternParams* q = sky.floatPattern()) {
    auto list = [&](const glm::vec4* v, int n) {
      nlohmann::ordered_json entries = nlohmann::ordered_json::array();
      for (int i = 0; i < n; ++i) entries.push_back(v4(v[i]));
      return entries;
    };
    out["pattern"] = {{"ambiguityRadius", q->ambiguityRadius}, {"ambiguityFrequency", q->ambiguityFrequency},
                      {"ambiguitySeed", q->ambiguitySeed}, {"cloudsEnabled", q->cloudsEnabled},
                      {"cloudCoverage", q->cloudCoverage}, {"cloudOpticalDepth", q->cloudOpticalDepth},
                      {"cloudFrequency", q->cloudFrequency}, {"cloudEdgeWidth", q->cloudEdgeWidth},
                      {"cloudSeed", q->cloudSeed}, {"cloudOctaves", q->cloudOctaves}, {"cloudBlobCount", q->cloudBlobCount},
                      {"cloudSplineCount", q->cloudSplineCount}, {"cloudTint", v4(q->cloudTint)},
                      {"cloudProjection", q->cloudProjection}, {"cloudType", q->cloudType}, {"cloudBaseKm", q->cloudBaseKm},
                      {"cloudThicknessKm", q->cloudThicknessKm}, {"cloudStepScale", q->cloudStepScale},
                      {"cloudShadowSteps", q->cloudShadowSteps},
                      {"cloudTier", q->cloudTier}, {"cloudWind", v4(q->cloudWind)},
                      {"cloudAmbientTop", v4(q->cloudAmbientTop)}, {"cloudAmbientBottom", v4(q->cloudAmbientBottom)},
                      {"cloudAirShadow", v4(q->cloudAirShadow)},
                      {"cloudBlobs", list(q->cloudBlobs, q->cloudBlobCount)},
                      {"cloudBlobStrengths", list(q->cloudBlobStrengths, (q->cloudBlobCount + 3) / 4)},
                      {"cloudVertices", list(q->cloudVertices, sky::gpu::kMaxCloudVertices)},
                      {"cloudSplineSpans", list(q->cloudSplineSpans, q->cloudSplineCount)},
                      {"cloudSplineBounds", list(q->cloudSplineBounds, q->cloudSplineCount)},
                      {"cloudSplineFill", list(q->cloudSplineFill, q->cloudSplineCount)}};
  }
  std::cout << out.dump(1) << "\n";
  return 0;
}

struct BenchArgs {
  std::string style;
  std::string plot;
  std::string presets = "styles";
  int autoStyles = -1;  // -1: no auto check
  bool quick = false;
  bool exportOnly = false;
  bool modelOnly = false;
  bool previewOnly = false;
  bool multipleScatteringOnly = false;
  bool cloudsOnly = false;
  bool cloudTiersOnly = false;
};

// The cloud tiers' chart beside the model's: "chart.svg" -> "chart-clouds.svg".
std::string cloudPlotPath(const std::string& plot) {
  const std::filesystem::path p(plot);
  return (p.parent_path() / (p.stem().string() + "-clouds" + p.extension().string())).string();
}

// The presets of a folder (every *.json but the schema, sorted), each under its file name.
std::vector<std::pair<std::string, sky::Style>> loadPresets(const std::string& folder) {
  std::vector<std::pair<std::string, sky::Style>> presets;
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec))
    if (e.path().extension() == ".json" && e.path().filename().string().find(".schema.") == std::string::npos)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    sky::StyleLoadResult r = sky::loadStyleFile(f.string());
    if (r.ok()) presets.emplace_back(f.filename().string(), *r.style);
  }
  return presets;
}

int runBench(const BenchArgs& a) {
  sky::Style style = loadStyleOrDefault(a.style);
  auto log = [](const std::string& s) { std::cerr << "aoas bench: " << s << "\n"; };
  if (a.cloudsOnly) {
    sky::CloudBenchOptions options;
    options.quick = a.quick;
    log("the cloud layer against the path tracer");
    std::cout << sky::formatCloudBench(sky::runCloudBench(loadPresets(a.presets), options, log), options) << "\n";
    return 0;
  }
  auto cloudTiers = [&](const std::string& plot) {
    sky::CloudTierBenchOptions options;
    options.quick = a.quick;
    log("the cloud tiers against the top tier");
    const std::vector<sky::CloudTierBenchRow> rows = sky::runCloudTierBench(loadPresets(a.presets), options, log);
    std::cout << sky::formatCloudTierBench(rows, options) << "\n";
    if (!plot.empty()) {
      if (const std::string error = sky::writeFileAtomically(plot, sky::cloudTierPlotSvg(rows)); !error.empty())
        throw CommandError{error};
      log("wrote the cloud tiers' chart to " + plot);
    }
  };
  if (a.cloudTiersOnly) {
    cloudTiers(a.plot);
    return 0;
  }
  if (a.multipleScatteringOnly) {
    sky::BenchOptions options;
    options.quick = a.quick;
    log("multiple scattering against the path tracer");
    std::cout << sky::formatMultipleScatteringBench(sky::runMultipleScatteringBench(options)) << "\n";
    return 0;
  }
  if (!a.exportOnly && !a.previewOnly) {
    sky::BenchOptions options;
    options.quick = a.quick;
    const sky::BenchReport report = sky::runModelBench(style, options, log);
    std::cout << sky::formatBenchReport(report) << "\n";
    if (!a.plot.empty()) {
      if (const std::string error = sky::writeFileAtomically(a.plot, sky::benchPlotSvg(report)); !error.empty())
        throw CommandError{error};
      log("wrote the speed/accuracy chart to " + a.plot);
    }
    if (a.autoStyles >= 0) {
      const std::vector<std::pair<std::string, sky::Style>> presets = loadPresets(a.presets);
      log("auto: " + std::to_string(presets.size()) + " presets from " + a.presets + " and " +
          std::to_string(a.autoStyles) + " random styles against the reference");
      std::cout << sky::formatAutoBench(sky::runAutoBench(presets, a.autoStyles, log)) << "\n";
    }
    cloudTiers(a.plot.empty() ? "" : cloudPlotPath(a.plot));
    log("pattern layer costs");
    std::cout << sky::formatPatternBench(sky::runPatternBench(style, options)) << "\n";
    log("atmosphere features skipped");
    std::cout << sky::formatFeatureBench(sky::runFeatureBench(style, options)) << "\n";
    log("multiple scattering against the path tracer");
    std::cout << sky::formatMultipleScatteringBench(sky::runMultipleScatteringBench(options)) << "\n";
  }
  if (!a.modelOnly) {
    std::string why, gpu = "none";
    if (auto r = sky::makeGpuRenderer(style, sky::ModelTier::ONeil, &why)) gpu = r->description();
    else gpu = "none (" + why + ")";
    sky::ExportBenchOptions options;
    options.quick = a.quick;
    std::cout << sky::formatPreviewBench(sky::runPreviewBench(style, options)) << "\n";
    if (!a.previewOnly) {
      std::cout << sky::formatGpuFeatureBench(sky::runGpuFeatureBench(style, options)) << "\n";
      std::cout << sky::formatExportBench(sky::runExportBench(style, options, log), gpu);
    }
  }
  return 0;
}

struct ExportArgs {
  std::string style;
  std::string outputDir = ".";
  std::string name;
  int size = 1024;
  std::string layout, format, target = "opengl", backend = "gpu", model;
  bool force = false, exrFloat = false, png16 = false, quiet = false;
};

// A one-line progress bar on a terminal (nothing when stderr is not one).
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && ::isatty(STDERR_FILENO)) {}
  void update(const sky::ExportProgress& p) {
    if (!enabled_) return;
    const int width = 30, filled = int(p.fraction * width + 0.5);
    std::fprintf(stderr, "\r[%s%s] %3d%% %-40.40s", std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(width - filled), ' ').c_str(), int(p.fraction * 100 + 0.5), p.stage.c_str());
    std::fflush(stderr);
  }
  ~ProgressBar() {
    if (enabled_) std::fprintf(stderr, "\r%80s\r", "");
  }

 private:
  bool enabled_;
};

int runExport(const ExportArgs& a) {
  sky::Style style = loadStyleOrDefault(a.style);
  sky::ExportOptions o;
  o.outputDir = a.outputDir;
  o.baseName = a.name;
  o.size = a.size;
  o.force = a.force;
  o.exrFloat = a.exrFloat;
  o.png16 = a.png16;
  o.model = tierOption(a.model);
  if (o.model == sky::ModelTier::Reference) throw CommandError{"--model: export renders oneil, lut, integrated or auto"};
  auto target = sky::parseTarget(a.target);
  if (!target)
    throw CommandError{"--target: expected opengl, unity, unreal, godot, threejs, babylon or blender, got \"" + a.target + "\""};
  o.target = *target;
  if (!a.layout.empty()) {
    o.layout = sky::parseLayout(a.layout);
    if (!o.layout) throw CommandError{"--layout: expected faces, strip, cross or equirect, got \"" + a.layout + "\""};
  }
  if (!a.format.empty()) {
    o.format = sky::parseImageFormat(a.format);
    if (!o.format) throw CommandError{"--format: expected exr, hdr or png, got \"" + a.format + "\""};
  }
  if (a.backend != "gpu" && a.backend != "cpu") throw CommandError{"--backend: expected gpu or cpu, got \"" + a.backend + "\""};
  o.backend = a.backend == "gpu" ? sky::Backend::Gpu : sky::Backend::Cpu;
  sky::ExportResult r;
  {
    ProgressBar bar(!a.quiet);
    r = sky::exportSky(style, o, [&](const sky::ExportProgress& p) { bar.update(p); });
  }
  for (const auto& w : r.warnings) std::cerr << "aoas: warning: " << w << "\n";
  if (!r.ok()) throw CommandError{sky::describeExportError(*r.error, sky::kCommandLineWords)};
  std::printf("exported %zu files in %.2f s (%s):\n", r.files.size(), r.seconds, r.backendDescription.c_str());
  for (const auto& f : r.files) std::printf("  %s\n", f.c_str());
  return 0;
}

int runValidate(const std::vector<std::string>& files) {
  int bad = 0;
  for (const auto& f : files) {
    sky::StyleLoadResult result = sky::loadStyleFile(f);
    for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
    for (const auto& e : result.errors) std::cerr << e << "\n";
    if (result.ok()) std::cout << f << ": valid\n";
    else ++bad;
  }
  return bad == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"AOAS Sky Studio: design stylized skies (Aesthetically-Oriented Atmospheric Scattering) "
               "and take them into any engine.\nA STYLE is a .json style file (see docs/style-format.md); "
               "without one, the built-in default style is used."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "aoas 0.1.0");

  RenderArgs render;
  CLI::App* renderCmd = app.add_subcommand("render", "Render one camera view of a style to a PNG (tone-mapped) or "
                                                     "EXR/HDR (linear radiance) image on the CPU, and print its path.");
  renderCmd->add_option("style", render.style, "Style file (default: the built-in default style)");
  renderCmd->add_option("-o,--output", render.output, "Output image: .png, .exr or .hdr")->capture_default_str();
  renderCmd->add_option("--size", render.size, "Image size WIDTHxHEIGHT")->capture_default_str();
  renderCmd->add_option("--yaw", render.yaw, "View azimuth in degrees (0 = -Z, 90 = +X)")->capture_default_str();
  renderCmd->add_option("--pitch", render.pitch, "View elevation in degrees")->capture_default_str();
  renderCmd->add_option("--fov", render.fov, "Vertical field of view in degrees")->capture_default_str();
  renderCmd->add_option("--model", render.model, "Model tier: oneil, lut, integrated, auto or reference (default: the style's)");
  renderCmd->add_option("--backend", render.backend, "gpu (headless EGL) or cpu")->capture_default_str();
  renderCmd->add_option("--threads", render.threads, "CPU worker threads (0 = all cores)")->capture_default_str();

  ParamsArgs params;
  CLI::App* paramsCmd = app.add_subcommand(
      "params", "Print, as JSON, the shader parameters the GPU renderer uploads for a style (SkyParams and PatternParams "
                "of shaders/*_types.glsl, in float): for engine integrators, and the three.js runtime's tests.");
  paramsCmd->add_option("style", params.style, "Style file (default: the built-in default style)");
  paramsCmd->add_option("--model", params.model, "Model tier: oneil, lut, integrated or auto (default: the style's)");

  SampleArgs sample;
  CLI::App* sampleCmd = app.add_subcommand(
      "sample", "Print a JSON array with the linear [r, g, b] radiance seen along each --dir (style frame, +Y up, "
                "-Z forward), for scripts and engine integrators.");
  sampleCmd->add_option("style", sample.style, "Style file (default: the built-in default style)");
  sampleCmd->add_option("--model", sample.model, "Model tier: oneil, lut, integrated, auto or reference (default: the style's)");
  sampleCmd->add_option("--backend", sample.backend, "gpu (headless EGL) or cpu")->capture_default_str();
  sampleCmd->add_option("--orders", sample.orders,
                        "With --model reference: path-trace this many scattering orders (all, or N; 1 is single "
                        "scattering) and print each radiance with its standard error");
  sampleCmd->add_option("--paths", sample.paths, "Paths per direction for --orders")->check(CLI::Range(1, 100000000));
  sampleCmd->add_option("--seed", sample.seed, "Seed for --orders (the same seed, the same result)");
  sampleCmd
      ->add_option("--guide", sample.guide,
                   "With --orders: the share of directions drawn from the path tracer's guide, where the sky's "
                   "light comes from (0: the phase functions alone)")
      ->check(CLI::Range(0.0, 1.0));
  sampleCmd->add_option("--dir", sample.dirs, "A direction x,y,z (normalised for you); repeat for more")
      ->required()
      ->allow_extra_args(false);

  BenchArgs bench;
  CLI::App* benchCmd = app.add_subcommand(
      "bench", "Measure each model tier's CPU cost per direction against its error versus the double-precision "
               "reference, on canonical skies derived from the style; prints a Markdown table.");
  benchCmd->add_option("style", bench.style, "Style file the canonical skies start from (default: built-in)");
  benchCmd->add_flag("--quick", bench.quick, "Few directions, sizes and runs (a smoke test, not for figures)");
  benchCmd->add_option("--plot", bench.plot,
                       "Also write the speed/accuracy chart (SVG) of the model table, and the cloud tiers' beside it "
                       "(NAME-clouds.svg)");
  benchCmd->add_option("--auto", bench.autoStyles,
                       "Check auto's choice against the reference on the presets and N seeded random styles")
      ->check(CLI::Range(0, 100000));
  benchCmd->add_option("--presets", bench.presets, "Folder of presets for --auto, --clouds-only and the cloud tiers (default: styles)");
  benchCmd->add_flag("--model-only", bench.modelOnly, "Only the model table (tiers: cost per direction vs error)");
  benchCmd->add_flag("--export-only", bench.exportOnly, "Only the export timings (GPU vs CPU, per tier)");
  benchCmd->add_flag("--preview-only", bench.previewOnly, "Only the editor preview's refresh (edit + frame)");
  benchCmd->add_flag("--multiple-scattering-only", bench.multipleScatteringOnly,
                     "Only multiple scattering against the path tracer (long: paths until 0.5 % standard error)");
  benchCmd->add_flag("--cloud-tiers-only", bench.cloudTiersOnly,
                     "Only the cloud tiers against the top tier (cost per direction vs error, the presets with a cloud "
                     "layer); with --plot, their chart");
  benchCmd->add_flag("--clouds-only", bench.cloudsOnly,
                     "Only the cloud layer against the path-traced cloud reference (long: the presets with a cloud "
                     "layer, three suns, viewers below and above)");

  ExportArgs exportArgs;
  CLI::App* exportCmd = app.add_subcommand(
      "export", "Export a style as the HDR cubemap or panorama an engine loads (faces px nx py ny pz nz, a 6x1 strip, "
                "a horizontal cross or a 2:1 equirect), with a sidecar <name>.aoas.json; see the README's engines table and docs/engines.md.");
  exportCmd->add_option("style", exportArgs.style, "Style file (default: the built-in default style)");
  exportCmd->add_option("-o,--output", exportArgs.outputDir, "Output folder (must exist)")->capture_default_str();
  exportCmd->add_option("--name", exportArgs.name, "File name stem (default: from the style's name)");
  exportCmd->add_option("--size", exportArgs.size, "Face size in pixels; a panorama is 2*size x size")->capture_default_str();
  exportCmd->add_option("--layout", exportArgs.layout, "faces, strip, cross or equirect (default: the target's)");
  exportCmd->add_option("--format", exportArgs.format, "exr, hdr or png (default: the target's)");
  exportCmd->add_option("--target", exportArgs.target, "opengl, unity, unreal, godot, threejs, babylon or blender")
      ->capture_default_str();
  exportCmd->add_option("--backend", exportArgs.backend, "gpu (headless EGL; falls back to cpu) or cpu")->capture_default_str();
  exportCmd->add_option("--model", exportArgs.model, "oneil, lut, integrated or auto (default: the style's)");
  exportCmd->add_flag("--force", exportArgs.force, "Overwrite existing files");
  exportCmd->add_flag("--exr-float", exportArgs.exrFloat, "Write 32-bit float EXR instead of half");
  exportCmd->add_flag("--png16", exportArgs.png16, "Write 16-bit PNG instead of 8-bit");
  exportCmd->add_flag("-q,--quiet", exportArgs.quiet, "No progress bar");

  std::vector<std::string> validateFiles;
  CLI::App* validateCmd = app.add_subcommand(
      "validate", "Check style files; exit 0 when all are valid, else 1 with one line per problem.");
  validateCmd->add_option("files", validateFiles, "Style files")->required();

  sky::editor::EditorOptions edit;
  CLI::App* editCmd = app.add_subcommand(
      "edit", "Open the live sky editor (a window: preview, panels, undo, export). Without a display it exports the "
              "style headlessly instead, to --output.");
  editCmd->add_option("style", edit.stylePath, "Style file to edit (a missing file is created on save)");
  editCmd->add_option("--script", edit.scriptPath,
                      "Run editor commands from FILE, one per frame (set POINTER VALUE, undo, redo, save PATH, "
                      "screenshot PATH, frames N, view, camera, quit)");
  editCmd->add_option("-o,--output", edit.fallbackOutputDir, "Output folder of the no-display export")
      ->capture_default_str();

  CLI11_PARSE(app, argc, argv);
  try {
    if (*renderCmd) return runRender(render);
    if (*sampleCmd) return runSample(sample);
    if (*paramsCmd) return runParams(params);
    if (*benchCmd) return runBench(bench);
    if (*validateCmd) return runValidate(validateFiles);
    if (*exportCmd) return runExport(exportArgs);
    if (*editCmd) {
      const sky::editor::EditorExit result = sky::editor::runEditor(edit);
      if (!result.error.empty()) throw CommandError{result.error};
      return result.code;
    }
  } catch (const CommandError& e) {
    std::cerr << "aoas: " << e.message << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "aoas: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

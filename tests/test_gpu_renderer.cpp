// The GPU renderer (headless EGL; llvmpipe here) against the CPU evaluator: every preset and
// random styles, every tier, the cloud layer and the ground modes, its tables baked in their own
// passes, what it compiles out, edits in place, and multiple scattering.
#include <doctest/doctest.h>

#include <OpenImageIO/imageio.h>
#include <epoxy/gl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <thread>
#include <chrono>
#include <optional>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "sky_core/auto_tier.h"
#include "sky_core/camera.h"
#include "sky_core/evaluator.h"
#include "sky_core/model.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"
#include "sky_export/exporter.h"
#include "sky_export/gpu_renderer.h"
#include "sky_export/image_io.h"
#include "sky_export/irradiance_sh.h"
#include "sky_export/renderer.h"
#include "sky_export/shader_assembly.h"
#include "sky_export/targets.h"
#include "export_test_support.h"
#include "random_style.h"

namespace {

namespace fs = std::filesystem;
using namespace sky;
using namespace sky::exporttest;

}  // namespace

// ------------------------------------------------------------------------------------------
// GPU against CPU.

// Both backends run the same float code (shaders/*.glsl; the CPU compiled with
// -ffp-contract=off) along the same texel directions (projection.glsl), but the GPU may fuse
// multiply-adds and has its own exp/pow/sqrt, so they differ by float rounding, ~1e-7..1e-6
// relative, amplified where the model subtracts or exponentiates. A texel whose direction
// straddles a discontinuity (the ground boundary, the planet's shadow edge, the sun disk's
// edge) may flip sides and differ entirely, so the criterion is robust: at least 99.5% of the
// values within 1e-4 relative (with an absolute floor of 1e-4 of the view's median value, for
// near-black texels such as a night ground), and the median within 1e-5.
// Measured here (Mesa 22.3.6 llvmpipe, LLVM 15), the 7 presets without the pattern layer x 2
// tiers: median relative difference <= 1.5e-7, 99.5th percentile <= 1.8e-6, every value
// within 1e-4 (the largest 5.4e-6); the 3 with ambiguity or clouds x 2 tiers: median <= 1.4e-7,
// 99.5th percentile <= 2.0e-5, the largest 3.8e-4 (the noise fields amplify rounding).
static void compareBackendsOnPresets(bool patterned) {
  int compared = 0;
  double worstMedian = 0, worstP995 = 0, worstMax = 0;
  for (const fs::path& file : presetFiles()) {
    const Style style = loadPreset(file);
    for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
      const ShaderFeatures features = shaderFeaturesFor(style, tier);
      if ((features.ambiguity || features.clouds) != patterned) continue;
      ++compared;
      const std::string presetName = file.filename().string();
      CAPTURE(presetName);
      const std::string tierName = toString(tier);
      CAPTURE(tierName);
      std::string error;
      std::unique_ptr<SkyRenderer> gpu = makeGpuRenderer(style, tier, &error);
      // No skip: this machine (and CI) has headless EGL; without it the GPU path is untested.
      REQUIRE_MESSAGE(gpu != nullptr, "cannot create the GPU renderer: " << error
                                          << " (needs EGL with EGL_MESA_platform_surfaceless or "
                                             "EGL_EXT_platform_device: Debian libegl1 + libgl1-mesa-dri)");
      REQUIRE(gpu->backend() == Backend::Gpu);
      std::unique_ptr<SkyRenderer> cpu = makeCpuRenderer(style, tier, 0);

      // The face holding the sun, the face looking away from it, and a turned panorama.
      const glm::dvec3 sun = directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg);
      const int sunFace = glCubeLookup(sun).face;
      const int awayFace = glCubeLookup(glm::dvec3(-sun.x, 1e-3, -sun.z)).face;
      std::vector<std::pair<RgbImage, RgbImage>> views;
      for (int face : {sunFace, awayFace})
        views.emplace_back(gpu->renderView(glFaceBasis(face), 24, 24), cpu->renderView(glFaceBasis(face), 24, 24));
      views.emplace_back(gpu->renderEquirect(48, 24, 0.3), cpu->renderEquirect(48, 24, 0.3));

      std::vector<double> rel;
      for (const auto& [g, c] : views) {
        REQUIRE(g.width == c.width);
        REQUIRE(g.height == c.height);
        REQUIRE(g.pixels.size() == c.pixels.size());
        // The absolute floor: 1e-4 of the view's median value.
        std::vector<float> sorted = c.pixels;
        std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
        const double floor = std::max(1e-4 * double(std::abs(sorted[sorted.size() / 2])), 1e-30);
        for (size_t i = 0; i < c.pixels.size(); ++i) {
          REQUIRE(std::isfinite(g.pixels[i]));
          rel.push_back(std::abs(double(g.pixels[i]) - c.pixels[i]) / std::max(std::abs(double(c.pixels[i])), floor));
        }
      }
      std::sort(rel.begin(), rel.end());
      const double median = rel[rel.size() / 2], p995 = rel[size_t(double(rel.size() - 1) * 0.995)];
      // lut reads a clear sky from its view table, through a log and an exp per plane: the GPU's
      // (llvmpipe's) are not libm's, which moves a pixel by up to 6e-4 (measured).
      const bool viewTable = tier == ModelTier::Lut && !patterned;
      const double bound = viewTable ? 1e-3 : 1e-4;
      const double within = double(std::count_if(rel.begin(), rel.end(), [&](double e) { return e <= bound; })) /
                            double(rel.size());
      CAPTURE(median);
      CAPTURE(p995);
      CAPTURE(rel.back());
      CHECK(within >= 0.995);
      CHECK(median <= 1e-5);
      worstMedian = std::max(worstMedian, median);
      worstP995 = std::max(worstP995, p995);
      worstMax = std::max(worstMax, rel.back());
    }
  }
  CHECK(compared >= 2);
  MESSAGE("GPU vs CPU, " << compared << " preset x tier pairs: worst median " << worstMedian
                         << ", worst 99.5th percentile " << worstP995 << ", worst value " << worstMax);
}

TEST_CASE("GPU (headless EGL) and CPU backends agree on every preset without ambiguity or clouds, every tier") {
  compareBackendsOnPresets(false);
}

// The pattern layer (ambiguity, clouds): the CPU evaluator applies it, so the GPU must too.
TEST_CASE("GPU (headless EGL) and CPU backends agree on the presets with ambiguity or clouds, every tier") {
  compareBackendsOnPresets(true);
}

// Two GPU renderers alive at once each keep their own context (and destroying one does not
// end the other's: EGL gives both the same display).
// No NaN on the GPU either: any style the loader accepts stays finite on the GPU too (its float arithmetic
// flushes denormals and fuses operations differently from the CPU's), before the image
// writer's guard: seeded random styles from the schema's whole range (tests/random_style.h),
// every fast tier (AOAS_PROPERTY_GPU_STYLES=N runs N), a 16 x 8 panorama (zenith, nadir and the horizon rows included) and the
// face towards the sun.
TEST_CASE("property: every style the loader accepts is finite and non-negative on the GPU, every tier") {
  const nlohmann::json schema = test::readStyleSchema();
  const std::uint64_t seed = test::envNumber("AOAS_PROPERTY_SEED", 20261217);
  const int count = int(test::envNumber("AOAS_PROPERTY_GPU_STYLES", 8));
  test::Random random(seed + 1);
  test::StyleGenerator generate(schema, random);
  int pixels = 0;
  int failures = 0;
  for (int n = 0; n < count; ++n) {
    nlohmann::json raw = generate.style();
    // llvmpipe takes 5-15 s to compile a program with the pattern layer (the CPU property test
    // runs the same code on every style): one style in eight keeps its pattern.
    if (n % 8 != 0) {
      raw["ambiguity"]["radiusDeg"] = 0;
      raw["clouds"]["density"] = 0;
    }
    const std::string source = "random style " + std::to_string(n) + " (seed " + std::to_string(seed + 1) + ")";
    const StyleLoadResult loaded = parseStyle(raw.dump(), source);
    REQUIRE_MESSAGE(loaded.ok(), source << " was refused: " << (loaded.errors.empty() ? "" : loaded.errors[0]));
    const Style& style = *loaded.style;
    for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
      if (std::getenv("AOAS_PROPERTY_VERBOSE")) std::cerr << source << ", " << toString(tier) << ": " << raw.dump() << std::endl;
      std::string error;
      const std::unique_ptr<SkyRenderer> gpu = makeGpuRenderer(style, tier, &error);
      REQUIRE_MESSAGE(gpu != nullptr, "cannot create the GPU renderer: " << error);
      const glm::dvec3 sun = directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg);
      for (const RgbImage& image : {gpu->renderEquirect(16, 9, 0.0), gpu->renderView(glFaceBasis(glCubeLookup(sun).face), 8, 8)}) {
        for (std::size_t i = 0; i < image.pixels.size(); ++i) {
          ++pixels;
          const float v = image.pixels[i];
          if (!(std::isfinite(v) && v >= 0.0f) && ++failures <= 8)
            FAIL_CHECK(source << ", " << std::string(toString(tier)) << ": value " << v << " at " << i << "\n  style: " << raw.dump());
        }
      }
    }
  }
  MESSAGE(count << " random styles on the GPU, " << pixels << " values, " << failures << " not finite or negative");
  CHECK(failures == 0);
}

TEST_CASE("GPU renderers are independent while several are alive") {
  Style a = defaultStyle(), b = defaultStyle();
  b.sun.intensity = 2.0 * a.sun.intensity;  // the sky is linear in it: b renders exactly twice as bright
  std::string error;
  auto ga = makeGpuRenderer(a, ModelTier::ONeil, &error);
  REQUIRE_MESSAGE(ga != nullptr, error);
  const ViewBasis view = glFaceBasis(4);
  const RgbImage before = ga->renderView(view, 8, 8);
  auto gb = makeGpuRenderer(b, ModelTier::Integrated, &error);
  REQUIRE_MESSAGE(gb != nullptr, error);
  const RgbImage bImage = gb->renderView(view, 8, 8);
  const RgbImage whileB = ga->renderView(view, 8, 8);
  gb.reset();
  const RgbImage afterB = ga->renderView(view, 8, 8);
  CHECK(whileB.pixels == before.pixels);
  CHECK(afterB.pixels == before.pixels);
  CHECK(bImage.pixels != before.pixels);
  CHECK(before.pixels[0] > 0.0f);
}

// The exporter really uses the GPU here (no silent fallback) and its files match a CPU export.
TEST_CASE("a GPU export matches a CPU export of the same style") {
  const Style style = sunStyle(60, 20);
  TempDir gpuDir, cpuDir;
  ExportOptions o = cpuOptions(gpuDir, EngineTarget::ThreeJs, 16);
  o.backend = Backend::Gpu;
  const ExportResult g = exportOk(style, o);
  std::string warnings;
  for (const std::string& w : g.warnings) warnings += w + "\n";
  CHECK_MESSAGE(g.warnings.empty(), warnings);
  CHECK(g.backendDescription.find("GPU") == 0);
  o.outputDir = cpuDir.str();
  o.backend = Backend::Cpu;
  const ExportResult c = exportOk(style, o);
  CHECK(c.backendDescription.find("CPU") == 0);
  const std::vector<RgbImage> gi = readImages(g), ci = readImages(c);
  REQUIRE(gi.size() == 6);
  REQUIRE(ci.size() == 6);
  // The criterion of the test above (auto picks lut here: read from its view table).
  const double bound = resolveAutoStyle(style).render.model == ModelTier::Lut ? 1e-3 : 1e-4;
  size_t close = 0, total = 0;
  for (size_t f = 0; f < 6; ++f)
    for (size_t i = 0; i < gi[f].pixels.size(); ++i, ++total)
      close += std::abs(gi[f].pixels[i] - ci[f].pixels[i]) <= bound * std::abs(ci[f].pixels[i]) + 1e-9;
  CHECK(double(close) / double(total) >= 0.995);
}


// ------------------------------------------------------------------------------------------
// The lut tier's transmittance table: the GPU bakes it in its own pass from the same model code.

TEST_CASE("the GPU's transmittance bake agrees with the CPU's within 1e-3 relative, every texel") {
  for (const std::string preset : {"default.json", "mars-sunset.json"}) {
    CAPTURE(preset);
    const fs::path file = fs::path(AOAS_SOURCE_DIR) / "styles" / preset;
    Style style = loadPreset(file);
    style.render.transmittanceWidth = 128;  // not the default: the size reaches the GPU too
    style.render.transmittanceHeight = 40;
    std::string error;
    auto gpu = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(gpu != nullptr, error);
    // The GPU's own pass, even where a software rasteriser would upload the CPU's table.
    gpu->setTableSource(GpuSkyRenderer::TableSource::Gpu);
    REQUIRE_MESSAGE(gpu->setStyle(style, ModelTier::Lut, &error), error);
    REQUIRE_FALSE(gpu->tablesFromCpu());
    const TransmittanceTable g = gpu->readTransmittanceTable();
    const SkyEvaluator cpu(style, ModelTier::Lut);
    const TransmittanceTable* c = cpu.transmittanceTable();
    REQUIRE(c != nullptr);
    REQUIRE(g.width == 128);
    REQUIRE(g.height == 40);
    REQUIRE(g.texels.size() == c->texels.size());
    double worst = 0;
    for (size_t i = 0; i < g.texels.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        REQUIRE(std::isfinite(g.texels[i][k]));
        worst = std::max(worst, std::abs(double(g.texels[i][k]) - c->texels[i][k]) / std::max(double(c->texels[i][k]), 1e-6));
      }
    CHECK(worst <= 1e-3);
    MESSAGE(preset << ": GPU vs CPU transmittance bake, largest relative difference " << worst);
  }
}

// The view table too: the GPU bakes it in one pass (three outputs) from the same model code;
// its planes (logarithms of the sums) agree with the CPU's within 1e-3, i.e. 1e-3 relative.
TEST_CASE("the GPU's view-table bake agrees with the CPU's within 1e-3 relative, every texel") {
  // (Not a structured binding: clang 14 cannot capture one in CAPTURE's lambda.)
  for (const auto& example : {std::pair<std::string, double>{"default.json", 20.0}, {"mars-sunset.json", 2.0},
                              {"default.json", -5.0}}) {
    const std::string& preset = example.first;
    const double elevation = example.second;
    CAPTURE(preset);
    CAPTURE(elevation);
    Style style = loadPreset(fs::path(AOAS_SOURCE_DIR) / "styles" / preset);
    style.sun.elevationDeg = elevation;
    std::string error;
    auto gpu = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(gpu != nullptr, error);
    gpu->setViewTableSize(96, 64);  // not the default: the size reaches the GPU too
    REQUIRE_MESSAGE(gpu->setStyle(style, ModelTier::Lut, &error), error);
    const ViewTable g = gpu->readViewTable();
    const SkyEvaluator cpu(style, ModelTier::Lut);
    gpu::SkyParams p = cpu.floatParams();
    const ViewTable c = bakeViewTable(p, *cpu.transmittanceTable(), cpu.multipleScatteringTable(), 96, 64);
    REQUIRE(g.width == 96);
    REQUIRE(g.height == 64);
    double worst = 0;
    for (int plane = 0; plane < 4; ++plane) {
      REQUIRE(g.planes[plane].size() == c.planes[plane].size());
      for (size_t i = 0; i < g.planes[plane].size(); ++i)
        for (int k = 0; k < 3; ++k) {
          REQUIRE(std::isfinite(g.planes[plane][i][k]));
          worst = std::max(worst, std::abs(double(g.planes[plane][i][k]) - c.planes[plane][i][k]));
        }
    }
    CHECK(worst <= 1e-3);
    MESSAGE(preset << ", sun " << elevation << ": GPU vs CPU view-table bake, largest difference in the log " << worst);
  }
}

// A scene pays only for the features it uses: a style without Mie scattering and without ozone
// gets a shader with both compiled out, whose pixels equal the full shader's.
TEST_CASE("Mie, ozone, the shadow test and an unseen ground compiled out of the GPU shader: pixels equal to them present, to float rounding") {
  Style style = defaultStyle();
  style.scattering.miePerKm = {0, 0, 0};
  style.scattering.mieAbsorptionPerKm = {0, 0, 0};
  style.atmosphere.ozone.enabled = false;
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Lut, ModelTier::Integrated}) {
    const std::string tierName = toString(tier);
    CAPTURE(tierName);
    const ShaderFeatures f = shaderFeaturesFor(style, tier);
    CHECK_FALSE(f.mie);
    CHECK_FALSE(f.ozone);
    CHECK(assembleSkyFragmentShader(f).find("#define AOAS_ENABLE_MIE 0") != std::string::npos);
    // The sun 30 degrees high: the planet's shadow cannot reach the view (its tests compiled out;
    // oneil has none); and the +Y face below shows no ground (compiled out there).
    CHECK_FALSE(f.planetShadow);
    std::string error;
    auto lean = GpuSkyRenderer::createHeadless(style, tier, &error);
    REQUIRE_MESSAGE(lean != nullptr, error);
    auto full = GpuSkyRenderer::createHeadless(style, tier, &error);
    REQUIRE_MESSAGE(full != nullptr, error);
    full->setCompileAllFeatures(true);
    REQUIRE_MESSAGE(full->setStyle(style, tier, &error), error);
    size_t differing = 0, compared = 0;
    double worst = 0;
    for (int face = 0; face < 6; ++face) {
      const RgbImage a = lean->renderView(glFaceBasis(face), 16, 16), b = full->renderView(glFaceBasis(face), 16, 16);
      REQUIRE(a.pixels.size() == b.pixels.size());
      for (size_t i = 0; i < a.pixels.size(); ++i, ++compared) {
        differing += std::memcmp(&a.pixels[i], &b.pixels[i], sizeof(float)) != 0;
        worst = std::max(worst, std::abs(double(a.pixels[i]) - b.pixels[i]) / std::max(std::abs(double(b.pixels[i])), 1e-30));
      }
    }
    CHECK(compared == 6 * 16 * 16 * 3);
    // Every removed term is multiplied by a zero coefficient, so the two builds compute the same
    // values; but the shader compiler schedules (and fuses) the remaining arithmetic of two
    // different programs differently, so on the GPU they agree to float rounding, not to the
    // bit (measured here: see the MESSAGE). The CPU build is compiled once, with
    // -ffp-contract=off, and its run-time skip is exact.
    CHECK(worst <= 1e-6);
    MESSAGE(tierName << ": Mie, ozone, the shadow test and (+Y face) the ground compiled out vs present: " << differing << " of " << compared
                     << " values differ, the largest by " << worst << " relative");
  }
}

// A 20 x 20 cube face drawn on the GPU is what the CPU draws, 99.5 % of its values within the
// tier's bound. lut: its view table's log/exp differ between llvmpipe and libm (<= 6e-4, see
// above); in twilight the sky near the planet's shadow falls by decades per degree, so the float
// rounding of a direction moves a pixel ~1000x more (measured: up to 4e-3).

static void checkFaceMatchesCpu(GpuSkyRenderer& gpu, SkyRenderer& cpu, int face, ModelTier tier, double sunElevation) {
  CAPTURE(face);
  const RgbImage a = gpu.renderView(glFaceBasis(face), 20, 20), b = cpu.renderView(glFaceBasis(face), 20, 20);
  REQUIRE(a.pixels.size() == b.pixels.size());
  const double bound = tier != ModelTier::Lut ? 1e-4 : sunElevation < 0.0 ? 5e-3 : 1e-3;
  size_t within = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    REQUIRE(std::isfinite(a.pixels[i]));
    within += std::abs(double(a.pixels[i]) - b.pixels[i]) / std::max(std::abs(double(b.pixels[i])), 1e-6) <= bound;
  }
  CHECK(double(within) >= 0.995 * double(a.pixels.size()));
}

// The cloud layer with perspective (AOAS_CLOUD_LAYER) draws on the GPU what the CPU draws: each
// cloud type, every tier, by day and at golden hour; the top face (overhead clouds) and a side
// face (the layer foreshortened into the horizon, with its haze); from the baked noise (the
// default's: the GPU reads the CPU's texels through its own filter) and from the computed one.
TEST_CASE("the cloud layer draws on the GPU what the CPU draws, every type and tier") {
  int compared = 0;
  for (CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus}) {
    for (double elevation : {30.0, 3.0}) {
      for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
        Style style = defaultStyle();
        style.clouds.projection = CloudProjection::Layer;
        style.clouds.type = type;
        style.clouds.coverage = 0.5;
        style.clouds.density = 2.0;
        style.sun.elevationDeg = elevation;
        const std::string tierName = toString(tier);
        CAPTURE(tierName);
        CAPTURE(int(type));
        CAPTURE(elevation);
        CHECK(shaderFeaturesFor(style, tier).cloudLayer);
        CHECK(shaderFeaturesFor(style, tier).cloudNoise);
        std::string error;
        auto g = GpuSkyRenderer::createHeadless(style, tier, &error);
        REQUIRE_MESSAGE(g != nullptr, error);
        auto c = makeCpuRenderer(style, tier, 0);
        for (int face : {2, 4}) {
          checkFaceMatchesCpu(*g, *c, face, tier, elevation);
          ++compared;
        }
      }
    }
  }
  CHECK(compared == 36);
  // The default style's noise is baked: the computed noise too, each type, on one tier.
  for (CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus}) {
    Style style = defaultStyle();
    style.clouds.projection = CloudProjection::Layer;
    style.clouds.noise = CloudNoise::Procedural;
    style.clouds.type = type;
    style.clouds.coverage = 0.5;
    style.clouds.density = 2.0;
    CAPTURE(int(type));
    CHECK_FALSE(shaderFeaturesFor(style, ModelTier::ONeil).cloudNoise);
    std::string error;
    auto g = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
    REQUIRE_MESSAGE(g != nullptr, error);
    auto c = makeCpuRenderer(style, ModelTier::ONeil, 0);
    checkFaceMatchesCpu(*g, *c, 2, ModelTier::ONeil, style.sun.elevationDeg);
  }
}

TEST_CASE("every cloud tier draws on the GPU what the CPU draws") {
  int compared = 0;
  for (CloudTier cloudTier : {CloudTier::Full, CloudTier::Fast}) {
    Style style = cumulusLayerStyle(0.5, 2.0);
    style.sun.elevationDeg = 30.0;
    style.render.cloudTier = cloudTier;
    const std::string tierName = toString(cloudTier);
    CAPTURE(tierName);
    std::string error;
    auto g = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
    REQUIRE_MESSAGE(g != nullptr, error);
    auto c = makeCpuRenderer(style, ModelTier::ONeil, 0);
    checkFaceMatchesCpu(*g, *c, 2, ModelTier::ONeil, 30.0);
    ++compared;
  }
  CHECK(compared == 2);
}

TEST_CASE("the GPU renderer's cloud tier override draws what a style of that tier draws, and says when it is cheaper") {
  Style style = cumulusLayerStyle(0.5, 2.0);
  style.render.cloudTier = CloudTier::Balanced;
  Style fast = style;
  fast.render.cloudTier = CloudTier::Fast;
  std::string error;
  auto g = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
  REQUIRE_MESSAGE(g != nullptr, error);
  auto f = GpuSkyRenderer::createHeadless(fast, ModelTier::ONeil, &error);
  REQUIRE_MESSAGE(f != nullptr, error);
  Camera camera;
  camera.pitchDeg = 40.0;
  const ViewBasis basis = cameraBasis(camera, 64, 40);
  const RgbImage balancedImage = g->renderView(basis, 64, 40);
  CHECK(g->setCloudTierOverride(CloudTier::Fast));
  const RgbImage overridden = g->renderView(basis, 64, 40);
  CHECK(overridden.pixels == f->renderView(basis, 64, 40).pixels);
  CHECK_FALSE(overridden.pixels == balancedImage.pixels);
  // Kept across an edit, and undone by nullopt.
  style.sun.azimuthDeg += 1.0;
  fast.sun.azimuthDeg += 1.0;
  REQUIRE(g->setStyle(style, ModelTier::ONeil, &error));
  REQUIRE(f->setStyle(fast, ModelTier::ONeil, &error));
  CHECK(g->renderView(basis, 64, 40).pixels == f->renderView(basis, 64, 40).pixels);
  CHECK_FALSE(g->setCloudTierOverride(std::nullopt));
  CHECK_FALSE(g->renderView(basis, 64, 40).pixels == f->renderView(basis, 64, 40).pixels);
  // Nothing to make cheaper: the style's own tier, or no cloud layer.
  CHECK_FALSE(f->setCloudTierOverride(CloudTier::Fast));
  auto clear = GpuSkyRenderer::createHeadless(defaultStyle(), ModelTier::ONeil, &error);
  REQUIRE(clear != nullptr);
  CHECK_FALSE(clear->setCloudTierOverride(CloudTier::Fast));
}

// Each ground mode is compiled into the GPU shader on its own (AOAS_GROUND_MODE); each must
// draw what the CPU draws, for every tier, from noon into twilight (where the lut tier's export
// draws the planet's shadow edge in its second, integrating pass).
TEST_CASE("every ground mode, compiled in, draws on the GPU what the CPU draws, every tier") {
  int compared = 0;
  for (GroundMode mode : {GroundMode::Lit, GroundMode::Horizon, GroundMode::Color}) {
    for (double elevation : {30.0, -4.0}) {
      for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
        Style style = defaultStyle();
        style.ground.mode = mode;
        style.sun.elevationDeg = elevation;
        const std::string tierName = toString(tier);
        CAPTURE(tierName);
        CAPTURE(int(mode));
        CAPTURE(elevation);
        CHECK(shaderFeaturesFor(style, tier).groundMode ==
              (mode == GroundMode::Lit ? gpu::kGroundLit : mode == GroundMode::Horizon ? gpu::kGroundHorizon : gpu::kGroundColor));
        std::string error;
        auto g = GpuSkyRenderer::createHeadless(style, tier, &error);
        REQUIRE_MESSAGE(g != nullptr, error);
        auto c = makeCpuRenderer(style, tier, 0);
        // A side face (sky, horizon and ground) away from the sun, and the nadir face.
        for (int face : {1, 3}) {
          checkFaceMatchesCpu(*g, *c, face, tier, elevation);
          ++compared;
        }
      }
    }
  }
  CHECK(compared == 3 * 2 * 3 * 2);
}

// An edit re-bakes only the tables whose inputs it changes (the sun's azimuth none: the view
// table is relative to the sun); whatever it keeps, the renderer edited in place must draw
// exactly what a fresh renderer of the edited style draws.
TEST_CASE("a lut renderer edited in place draws what a fresh one draws, keeping only the tables it may") {
  struct Edit {
    const char* what;
    void (*apply)(Style&);
    bool keepsTransmittance, keepsView;
  };
  const Edit edits[] = {
      {"sun azimuth", [](Style& s) { s.sun.azimuthDeg += 40.0; }, true, true},
      {"ground colour", [](Style& s) { s.ground.color = {0.5, 0.2, 0.1}; }, true, true},
      {"sun elevation", [](Style& s) { s.sun.elevationDeg -= 6.0; }, true, false},
      {"sun intensity", [](Style& s) { s.sun.intensity *= 1.5; }, true, false},
      {"Rayleigh scale height", [](Style& s) { s.atmosphere.rayleighScaleHeightKm += 0.5; }, false, false},
  };
  Style base = defaultStyle();
  base.render.model = ModelTier::Lut;
  base.sun.elevationDeg = 4.0;
  for (const Edit& edit : edits) {
    const std::string what = edit.what;
    CAPTURE(what);
    Style edited = base;
    edit.apply(edited);
    const gpu::SkyParams a = toFloat(makeSkyParams(base, ModelTier::Lut)), b = toFloat(makeSkyParams(edited, ModelTier::Lut));
    CHECK(sameTransmittanceInputs(a, b) == edit.keepsTransmittance);
    CHECK(sameViewTableInputs(a, b) == edit.keepsView);
    std::string error;
    auto inPlace = GpuSkyRenderer::createHeadless(base, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(inPlace != nullptr, error);
    const ViewTable before = inPlace->readViewTable();
    REQUIRE_MESSAGE(inPlace->setStyle(edited, ModelTier::Lut, &error), error);
    auto fresh = GpuSkyRenderer::createHeadless(edited, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(fresh != nullptr, error);
    const ViewTable after = inPlace->readViewTable(), wanted = fresh->readViewTable();
    REQUIRE(after.planes[0].size() == wanted.planes[0].size());
    CHECK(std::memcmp(after.planes[0].data(), wanted.planes[0].data(), after.planes[0].size() * sizeof(glm::vec3)) == 0);
    CHECK((std::memcmp(before.planes[0].data(), after.planes[0].data(), after.planes[0].size() * sizeof(glm::vec3)) == 0) ==
          edit.keepsView);
    for (int face : {0, 1, 4}) {
      const RgbImage x = inPlace->renderView(glFaceBasis(face), 16, 16), y = fresh->renderView(glFaceBasis(face), 16, 16);
      REQUIRE(x.pixels.size() == y.pixels.size());
      CHECK(std::memcmp(x.pixels.data(), y.pixels.data(), x.pixels.size() * sizeof(float)) == 0);
    }
    // The CPU evaluator borrows its predecessor's transmittance table the same way.
    const SkyEvaluator first(base, ModelTier::Lut), second(edited, EvaluatorOptions{.tier = ModelTier::Lut, .previous = &first});
    CHECK((second.transmittanceTable() == first.transmittanceTable()) == edit.keepsTransmittance);
    const SkyEvaluator alone(edited, ModelTier::Lut);
    for (const glm::dvec3& d : {glm::dvec3(0, 1, 0), glm::dvec3(0.6, 0.05, -0.8), glm::dvec3(0, -0.3, 1)})
      CHECK(second.radiance(d) == alone.radiance(d));
  }
}

// The host's proofs behind two compile-outs. planetShadowPossible: when it says no, every view
// ray of the style keeps r mu_s >= its far end (the CPU's per-ray skip), so no point is shadowed;
// and it says no from about 8 degrees for Earth (the longest ray, 876 km, over r = 6360 km).
// groundPossibleInView: the +Y cube face cannot see the ground, the side faces can.
TEST_CASE("the shadow test and the ground are compiled out only where no view ray needs them") {
  struct Planet {
    double radius, top, viewer;
  };
  for (const Planet& planet : {Planet{6360, 60, 0}, Planet{6360, 60, 30}, Planet{1000, 150, 5}, Planet{3390, 40, 120}}) {
    CAPTURE(planet.radius);
    CAPTURE(planet.viewer);
    double firstWithout = 100;
    for (double elevation = 90; elevation >= -10; elevation -= 0.25) {
      Style style = defaultStyle();
      style.atmosphere.planetRadiusKm = planet.radius;
      style.atmosphere.atmosphereHeightKm = planet.top;
      style.viewer.altitudeKm = planet.viewer;
      style.sun.elevationDeg = elevation;
      if (planetShadowPossible(style)) continue;
      firstWithout = elevation;
      const gpu::SkyParams p = toFloat(makeSkyParams(style, ModelTier::Lut));
      const float h = p.viewerAltitude, R = p.planetRadius;
      for (int i = 0; i <= 4000; ++i) {
        const float mu = -1.0f + 2.0f * float(i) / 4000.0f;
        const gpu::RaySegment seg = gpu::atmosphereSegment(R, p.atmosphereHeight, h, mu);
        if (seg.valid) REQUIRE((R + h) * p.sunDirection.y >= seg.tEnd);
      }
    }
    if (planet.radius == 6360 && planet.viewer == 0) CHECK(firstWithout == doctest::Approx(8.0).epsilon(0.05));
  }
  CHECK_FALSE(groundPossibleInView(glFaceBasis(2).forward, glFaceBasis(2).right, glFaceBasis(2).down));
  for (int face : {0, 1, 3, 4, 5})
    CHECK(groundPossibleInView(glFaceBasis(face).forward, glFaceBasis(face).right, glFaceBasis(face).down));
  Camera up;
  up.pitchDeg = 60.0;
  up.fovYDeg = 60.0;
  const ViewBasis b = cameraBasis(up, 160, 90);
  CHECK_FALSE(groundPossibleInView(b.forward, b.right, b.down));
}

// Multiple scattering on the GPU: psi_ms baked in its own pass from the same model code agrees
// with the CPU's bake, and every tier draws what the CPU draws with it on.
TEST_CASE("multiple scattering: the GPU's psi_ms bake agrees with the CPU's, and GPU and CPU draw the same sky with it") {
  for (double elevation : {30.0, -4.0}) {
    CAPTURE(elevation);
    Style style = defaultStyle();
    style.sun.elevationDeg = elevation;
    style.atmosphere.multipleScattering = 1.0;
    style.ground.albedo = Rgb{0.3, 0.3, 0.3};
    for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
      const std::string tierName = toString(tier);
      CAPTURE(tierName);
      CHECK(shaderFeaturesFor(style, tier).multipleScattering);
      std::string error;
      auto g = GpuSkyRenderer::createHeadless(style, tier, &error);
      REQUIRE_MESSAGE(g != nullptr, error);
      // By default a software rasteriser uploads the CPU's tables and a GPU bakes its own.
      CHECK(g->tablesFromCpu() == g->softwareRasteriser());
      auto c = makeCpuRenderer(style, tier, 0);
      if (tier == ModelTier::Lut) {
        const SkyEvaluator cpu(style, tier);
        REQUIRE(cpu.multipleScatteringTable() != nullptr);
        const MultipleScatteringTable& m = *cpu.multipleScatteringTable();
        // Uploaded: the CPU's table exactly, and the same draws as the GPU's own bake (below).
        g->setTableSource(GpuSkyRenderer::TableSource::Cpu);
        REQUIRE_MESSAGE(g->setStyle(style, tier, &error), error);
        REQUIRE(g->tablesFromCpu());
        const MultipleScatteringTable up = g->readMultipleScatteringTable();
        REQUIRE(up.texels.size() == m.texels.size());
        CHECK(std::memcmp(up.texels.data(), m.texels.data(), m.texels.size() * sizeof(glm::vec3)) == 0);
        const TransmittanceTable upT = g->readTransmittanceTable();
        REQUIRE(upT.texels.size() == cpu.transmittanceTable()->texels.size());
        CHECK(std::memcmp(upT.texels.data(), cpu.transmittanceTable()->texels.data(), upT.texels.size() * sizeof(glm::vec3)) == 0);
        for (int face : {1, 2, 3}) checkFaceMatchesCpu(*g, *c, face, tier, elevation);
        // The GPU's own pass.
        g->setTableSource(GpuSkyRenderer::TableSource::Gpu);
        REQUIRE_MESSAGE(g->setStyle(style, tier, &error), error);
        REQUIRE_FALSE(g->tablesFromCpu());
        const MultipleScatteringTable gm = g->readMultipleScatteringTable();
        REQUIRE(gm.texels.size() == m.texels.size());
        REQUIRE(m.width % gpu::kMsPlanes == 0);
        const size_t w = size_t(m.width / gpu::kMsPlanes);  // each row: psi_ms, then the moments over L2
        double worst = 0, worstMoment = 0;
        for (size_t i = 0; i < m.texels.size(); ++i) {
          // psi_ms relative to itself; the moments (ratios in [-1, 1]) as they are.
          const bool psi = i % size_t(m.width) < w;
          for (int k = 0; k < 3; ++k) {
            REQUIRE(std::isfinite(gm.texels[i][k]));
            const double d = std::abs(double(gm.texels[i][k]) - m.texels[i][k]);
            if (psi) worst = std::max(worst, d / std::max(double(m.texels[i][k]), 1e-6));
            else worstMoment = std::max(worstMoment, d);
          }
        }
        CHECK(worst <= 1e-3);
        CHECK(worstMoment <= 1e-3);
        MESSAGE("moments over the second order: GPU vs CPU bake, largest difference " << worstMoment);
        MESSAGE("psi_ms: GPU vs CPU bake, largest difference relative to psi_ms " << worst);
      } else {
        for (int face : {1, 2, 3}) checkFaceMatchesCpu(*g, *c, face, tier, elevation);  // as created
        g->setTableSource(g->tablesFromCpu() ? GpuSkyRenderer::TableSource::Gpu : GpuSkyRenderer::TableSource::Cpu);
        REQUIRE_MESSAGE(g->setStyle(style, tier, &error), error);
      }
      for (int face : {1, 2, 3}) checkFaceMatchesCpu(*g, *c, face, tier, elevation);
    }
  }
}

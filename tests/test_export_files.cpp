// The export's files: the same bytes every time, every format read back through OpenImageIO with
// the style in its metadata, the sidecar and its irradiance SH, half-float overflow, and what a
// refused or cancelled export leaves behind (nothing).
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

TEST_CASE("an image holding a NaN or an Inf is refused, not written as black") {
  TempDir dir;
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    for (const char* ext : {".png", ".exr", ".hdr"}) {
      RgbImage image;
      image.width = 4;
      image.height = 3;
      image.pixels.assign(4 * 3 * 3, 0.5f);
      image.pixels[(2 * 4 + 1) * 3 + 2] = bad;  // pixel (1, 2), blue
      const std::string path = (dir.path / (std::string("bad") + ext)).string();
      const std::string error = writeImage(path, image, ImageWriteOptions{});
      CHECK(error == path + ": internal error: 1 values are not finite (the first at pixel 1, 2); nothing written "
                            "(a bug: please report it with the style)");
      CHECK_FALSE(fs::exists(path));
      CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()) == 0);
    }
  }
}


// ------------------------------------------------------------------------------------------
// Formats, metadata and the sidecar.

namespace {

// A face with the sun disk in it and sky values from ~0.05 to the disk's ~2e4.
RgbImage formatTestImage(const Style& style) {
  std::unique_ptr<SkyRenderer> cpu = makeCpuRenderer(style, std::nullopt, 0);
  return cpu->renderView(glFaceBasis(glCubeLookup(directionFromAzimuthElevation(60, 20)).face), 32, 32);
}

}  // namespace

namespace {
// Every file of a directory, by name, as bytes.
std::map<std::string, std::string> bytesOfFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& name : filesIn(dir)) {
    std::ifstream in(dir / name, std::ios::binary);
    files[name] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return files;
}

// Sets an environment variable for a scope, and puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* was = std::getenv(name)) previous_ = was;
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  ~ScopedEnv() {
    if (previous_) setenv(name_.c_str(), previous_->c_str(), 1);
    else unsetenv(name_.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> previous_;
};
}  // namespace

// The same style and options give the same bytes, every format: no header carries the time of
// the export unless SOURCE_DATE_EPOCH names one (then every image carries that time, the same in
// every run); a malformed one refuses the export, naming the variable, before anything is written.
TEST_CASE("exports are the same bytes every time, and carry SOURCE_DATE_EPOCH's date when it is set") {
  const Style style = sunStyle(60, 20);
  for (const auto& formatAndLayout : {std::pair{ImageFormat::Exr, CubeLayout::Faces}, std::pair{ImageFormat::Png, CubeLayout::Faces},
                                      std::pair{ImageFormat::Hdr, CubeLayout::Equirect}}) {
    const ImageFormat format = formatAndLayout.first;
    const CubeLayout layout = formatAndLayout.second;
    CAPTURE(int(format));
    const auto exportTo = [&](const TempDir& dir) {
      ExportOptions o = cpuOptions(dir, EngineTarget::OpenGL, 8);
      o.format = format;
      o.layout = layout;
      o.exrFloat = false;
      exportOk(style, o);
      return bytesOfFiles(dir.path);
    };
    std::map<std::string, std::string> first, again;
    {
      const ScopedEnv unset("SOURCE_DATE_EPOCH", nullptr);
      TempDir a, b;
      first = exportTo(a);
      std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a clock in the header would move
      again = exportTo(b);
    }
    REQUIRE(first.size() >= 2);
    CHECK(first == again);
    const ScopedEnv epoch("SOURCE_DATE_EPOCH", "1700000000");  // 2023-11-14 22:13:20 UTC
    TempDir c;
    const auto dated = exportTo(c);
    CHECK(dated.size() == first.size());
    if (format == ImageFormat::Exr) {
      CHECK(imageDateTime() == "2023:11:14 22:13:20");
      for (const auto& [name, bytes] : dated)
        if (name.size() > 4 && name.substr(name.size() - 4) == ".exr") {
          auto in = OIIO::ImageInput::open((c.path / name).string());
          REQUIRE(in);
          CHECK(in->spec().get_string_attribute("DateTime") == "2023:11:14 22:13:20");
        }
    }
  }
  for (const char* bad : {"yesterday", "-5", "17e8", "12 "}) {
    CAPTURE(std::string(bad));
    const ScopedEnv epoch("SOURCE_DATE_EPOCH", bad);
    std::string error;
    CHECK(imageDateTime(&error).empty());
    CHECK(error == std::string("SOURCE_DATE_EPOCH: expected a whole number of seconds since 1970-01-01 00:00 UTC, got \"") +
                       bad + "\"");
    TempDir d;
    ExportOptions o = cpuOptions(d, EngineTarget::OpenGL, 8);
    const ExportResult r = exportSky(style, o);
    CHECK_FALSE(r.ok());
    CHECK(cliError(r).find("SOURCE_DATE_EPOCH: expected a whole number") != std::string::npos);
    CHECK(filesIn(d.path).empty());
  }
}

TEST_CASE("each format reads back through OpenImageIO within its precision, with the style in its metadata") {
  const Style style = sunStyle(60, 20);
  const std::string styleJson = serializeStyle(style);
  const RgbImage linear = formatTestImage(style);
  TempDir dir;
  auto write = [&](const std::string& name, bool exrHalf, bool png16) {
    RgbImage copy = linear;  // writeImage sanitises in place
    ImageWriteOptions o;
    o.tonemap = style.tonemap;
    o.exrHalf = exrHalf;
    o.png16 = png16;
    o.styleJson = styleJson;
    const std::string path = (dir.path / name).string();
    const std::string error = writeImage(path, copy, o);
    REQUIRE_MESSAGE(error.empty(), error);
    return path;
  };
  std::map<std::string, bool> metadata;
  auto readChecked = [&](const std::string& path) {
    std::string json;
    RgbImage img = readBack(path, &json);
    REQUIRE(img.width == linear.width);
    REQUIRE(img.height == linear.height);
    metadata[fs::path(path).extension().string() + (fs::path(path).filename().string().find("16") != std::string::npos ? "16" : "")] =
        json == styleJson;
    return img;
  };

  SUBCASE("EXR float is exact") {
    const RgbImage back = readChecked(write("float.exr", false, false));
    CHECK(back.pixels == linear.pixels);
    CHECK(metadata[".exr"]);
  }
  SUBCASE("EXR half is within half's rounding (2^-11 relative; 1e-3 asserted)") {
    const RgbImage back = readChecked(write("half.exr", true, false));
    double worst = 0;
    for (size_t i = 0; i < linear.pixels.size(); ++i) {
      const double v = linear.pixels[i], e = std::abs(back.pixels[i] - v);
      CHECK(e <= 1e-3 * v + 6e-8);  // 6e-8: the spacing of half's subnormals
      worst = std::max(worst, e / std::max(v, 1e-30));
    }
    CHECK(metadata[".exr"]);
    MESSAGE("half EXR: largest relative error " << worst);
  }
  SUBCASE("HDR (RGBE) is within 1% of each texel's largest channel") {
    const RgbImage back = readChecked(write("rgbe.hdr", true, false));
    double worst = 0;
    for (int y = 0; y < linear.height; ++y)
      for (int x = 0; x < linear.width; ++x) {
        const glm::dvec3 v = texel(linear, x, y), b = texel(back, x, y);
        const double e = maxAbs(b - v) / maxAbs(v);  // the shared exponent: error relative to the largest
        CHECK(e <= 0.01);
        worst = std::max(worst, e);
      }
    // OpenImageIO's .hdr writer keeps no text metadata: the sidecar is the only carrier there.
    MESSAGE("RGBE: largest error relative to the texel's largest channel " << worst
                                                                              << "; style in metadata: " << metadata[".hdr"]);
  }
  for (bool png16 : {false, true}) {
    SUBCASE(png16 ? "PNG 16-bit is the tone-mapped sRGB value within 1 LSB + dither"
                  : "PNG 8-bit is the tone-mapped sRGB value within 1 LSB + dither") {
      const RgbImage back = readChecked(write(png16 ? "ldr16.png" : "ldr8.png", true, png16));
      // The writer rounds value * scale + a triangular dither in (-1, 1) LSB: at most 1.5 LSB
      // off, unbiased, and more than half an LSB off somewhere (the dither is there).
      const double scale = png16 ? 65535.0 : 255.0;
      double worst = 0, sum = 0;
      size_t beyondHalf = 0;
      for (int y = 0; y < linear.height; ++y)
        for (int x = 0; x < linear.width; ++x) {
          const glm::vec3 want = gpu::tonemapToSrgb(glm::vec3(texel(linear, x, y)), float(style.tonemap.exposure),
                                                    toneOperatorId(style.tonemap.op));
          for (int c = 0; c < 3; ++c) {
            const double e = (double(texel(back, x, y)[c]) - double(want[c])) * scale;
            worst = std::max(worst, std::abs(e));
            sum += e;
            beyondHalf += std::abs(e) > 0.5;
          }
        }
      CHECK(worst <= 1.5 + 1e-3);
      CHECK(std::abs(sum / double(linear.pixels.size())) < 0.1);
      CHECK(beyondHalf > 0);
      CHECK(metadata[png16 ? ".png16" : ".png"]);
      MESSAGE(std::string(png16 ? "PNG16" : "PNG8") << ": largest error " << worst << " LSB, mean " << sum / double(linear.pixels.size()));
    }
  }
}

// The sidecar is built from what an export planned and measured, without a renderer: the files
// in the order given, each face's basis, the sun as the ground sees it in the engine's axes, the
// SH as accumulated, and the style itself.
TEST_CASE("the sidecar is built without rendering: the files, the faces, the sun and the SH as given") {
  const Style style = sunStyle(60, 20);
  ExportOptions o;
  o.target = EngineTarget::Unreal;
  o.size = 32;
  ShAccumulator sh;
  for (int i = 0; i < 9; ++i) sh.coefficients[size_t(i)] = glm::dvec3(0.1 * i, 0.2 * i, -0.05 * i);
  sh.solidAngle = 4.0 * kPi;
  const std::vector<std::string> images = {"out/x_equirect.hdr"};
  const nlohmann::ordered_json side = buildSidecar(style, o, CubeLayout::Equirect, ImageFormat::Hdr, images, sh);
  CHECK(side.at("format") == "aoas-export");
  CHECK(side.at("target") == "unreal");
  CHECK(side.at("layout") == "equirect");
  CHECK(side.at("faceSize") == 32);
  CHECK(side.at("files").size() == 1);
  CHECK(side.at("files")[0].at("file") == "x_equirect.hdr");
  CHECK_FALSE(side.contains("cubeLookup"));
  CHECK(side.contains("equirect"));
  const GroundSun sun = groundSun(style);
  const TargetConvention& t = targetConvention(EngineTarget::Unreal);
  const glm::dvec3 engine = styleToWorld(t) * sun.direction;
  for (int c = 0; c < 3; ++c) {
    CHECK(side.at("sun").at("direction")[size_t(c)].get<double>() == doctest::Approx(sun.direction[c]));
    CHECK(side.at("sun").at("directionEngine")[size_t(c)].get<double>() == doctest::Approx(engine[c]));
  }
  CHECK(side.at("sun").at("intensity").get<double>() == doctest::Approx(sun.intensity));
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c)
      CHECK(side.at("irradianceSH").at("coefficients")[size_t(i)][size_t(c)].get<double>() ==
            doctest::Approx(sh.coefficients[size_t(i)][c]));
  CHECK(side.at("irradianceSH").at("solidAngle").get<double>() == doctest::Approx(4.0 * kPi));
  CHECK(side.at("style") == styleToJson(style));
  // Faces: one entry per face, in the order given, each with its face and basis.
  std::vector<std::string> faces;
  for (int f = 0; f < 6; ++f) faces.push_back("out/x_" + std::string(kFaceIds[size_t(f)]) + ".exr");
  o.target = EngineTarget::OpenGL;
  const nlohmann::ordered_json cube = buildSidecar(style, o, CubeLayout::Faces, ImageFormat::Exr, faces, sh);
  REQUIRE(cube.at("files").size() == 6);
  CHECK(cube.contains("cubeLookup"));
  for (int f = 0; f < 6; ++f) {
    CHECK(cube.at("files")[size_t(f)].at("face") == kFaceAxes[size_t(f)]);
    const ViewBasis b = targetFaceBasis(targetConvention(EngineTarget::OpenGL), f);
    for (int c = 0; c < 3; ++c) CHECK(cube.at("files")[size_t(f)].at("forward")[size_t(c)].get<double>() == doctest::Approx(b.forward[c]));
  }
}

TEST_CASE("an export's images carry the style, and its sidecar describes exactly what was written") {
  const Style style = sunStyle(60, 20);
  for (ImageFormat format : {ImageFormat::Exr, ImageFormat::Hdr, ImageFormat::Png}) {
    for (CubeLayout layout : {CubeLayout::Faces, CubeLayout::Equirect}) {
      const std::string formatName = toString(format);
      CAPTURE(formatName);
      const std::string layoutName = toString(layout);
      CAPTURE(layoutName);
      TempDir dir;
      ExportOptions o = cpuOptions(dir, EngineTarget::Unity, 8);
      o.format = format;
      o.layout = layout;
      o.exrFloat = false;
      const ExportResult r = exportOk(style, o);
      const size_t images = layout == CubeLayout::Faces ? 6 : 1;
      REQUIRE(r.files.size() == images + 1);
      // Exactly these files are in the folder: nothing staged or temporary is left.
      std::vector<std::string> written;
      for (const std::string& f : r.files) written.push_back(fs::path(f).filename().string());
      std::vector<std::string> sorted = written;
      std::sort(sorted.begin(), sorted.end());
      CHECK(filesIn(dir.path) == sorted);
      const std::string sidecarPath = r.files.back();
      REQUIRE(fs::path(sidecarPath).filename().string() == safeFileStem(style.name) + ".aoas.json");
      for (size_t i = 0; i < images; ++i) {
        CHECK(fs::path(r.files[i]).extension().string() == fileExtension(format));
        if (layout == CubeLayout::Faces) CHECK(written[i].find(std::string("_") + kFaceIds[i]) != std::string::npos);
        std::string json;
        const RgbImage img = readBack(r.files[i], &json);
        CHECK(img.width == (layout == CubeLayout::Faces ? 8 : 16));
        CHECK(img.height == 8);
        // .hdr cannot keep it (OpenImageIO writes no text into RGBE headers): the sidecar has it.
        if (format != ImageFormat::Hdr) CHECK(json == serializeStyle(style));
      }

      std::ifstream in(sidecarPath);
      const nlohmann::json side = nlohmann::json::parse(in);
      CHECK(side.at("format") == "aoas-export");
      CHECK(side.at("version") == 2);  // 2: engineWorld and cubeLookup replaced frame.engineToStyle
      CHECK(side.at("engineWorld").at("axes") == "left-handed, +Y up, +Z forward");
      CHECK(side.contains("cubeLookup") == (layout != CubeLayout::Equirect));
      CHECK(side.contains("equirect") == (layout == CubeLayout::Equirect));
      CHECK(side.at("target") == "unity");
      CHECK(side.at("layout") == toString(layout));
      CHECK(side.at("imageFormat") == toString(format));
      CHECK(side.at("faceSize") == 8);
      REQUIRE(side.at("files").size() == images);
      for (size_t i = 0; i < images; ++i) {
        CHECK(side["files"][i].at("file") == written[i]);
        if (layout == CubeLayout::Faces) CHECK(side["files"][i].at("face") == kFaceAxes[i]);
      }
      const auto& sun = side.at("sun");
      glm::dvec3 direction, colour;
      for (int c = 0; c < 3; ++c) {
        direction[c] = sun.at("direction").at(c).get<double>();
        colour[c] = sun.at("color").at(c).get<double>();
        CHECK(std::isfinite(sun.at("directionEngine").at(c).get<double>()));
      }
      const double intensity = sun.at("intensity").get<double>();
      CHECK(std::isfinite(intensity));
      CHECK(intensity > 0);
      CHECK(glm::length(direction - directionFromAzimuthElevation(60, 20)) < 1e-9);
      CHECK(std::isfinite(colour.x + colour.y + colour.z));
      CHECK(maxAbs(colour) == doctest::Approx(1.0));
      CHECK(std::min({colour.x, colour.y, colour.z}) > 0);
      // The style in the sidecar loads back to the same style.
      const StyleLoadResult back = parseStyle(side.at("style").dump(), "sidecar");
      REQUIRE(back.ok());
      CHECK(serializeStyle(*back.style) == serializeStyle(style));
    }
  }
}

// ------------------------------------------------------------------------------------------
// Half overflow.

TEST_CASE("a sun disk brighter than half float's 65504 is clamped with a warning, and --exr-float keeps it") {
  Style style = sunStyle(0, 30, 6.0);  // covers texel centres of a 16-texel face
  style.sun.intensity = 20;
  style.sun.disk.intensity = 1e4;  // disk radiance ~20 * 1e4 * transmittance ~ 1.6e5
  const int n = 16;
  const int sunFace = glCubeLookup(directionFromAzimuthElevation(0, 30)).face;
  const RgbImage truth = makeCpuRenderer(style, std::nullopt, 0)->renderView(glFaceBasis(sunFace), n, n);
  const float peak = *std::max_element(truth.pixels.begin(), truth.pixels.end());
  REQUIRE(peak > 65504.0f);

  TempDir halfDir, floatDir;
  ExportOptions o = cpuOptions(halfDir, EngineTarget::OpenGL, n);
  o.exrFloat = false;
  const ExportResult half = exportOk(style, o);
  REQUIRE(half.warnings.size() == 1);
  CHECK(half.warnings[0].find("above 65504 were clamped") != std::string::npos);
  CHECK(half.warnings[0].find("--exr-float") != std::string::npos);
  const RgbImage halfFace = readBack(half.files[size_t(sunFace)]);
  CHECK(*std::max_element(halfFace.pixels.begin(), halfFace.pixels.end()) == 65504.0f);

  o.outputDir = floatDir.str();
  o.exrFloat = true;
  const ExportResult full = exportOk(style, o);
  CHECK(full.warnings.empty());
  const RgbImage floatFace = readBack(full.files[size_t(sunFace)]);
  CHECK(floatFace.pixels == truth.pixels);
}

// ------------------------------------------------------------------------------------------
// Failures leave nothing behind.

TEST_CASE("a cancelled or refused export writes nothing") {
  const Style style = defaultStyle();
  TempDir dir;
  SUBCASE("cancelled") {
    std::atomic<bool> cancel{true};
    const ExportResult r = exportSky(style, cpuOptions(dir, EngineTarget::OpenGL, 8), {}, &cancel);
    CHECK(cliError(r) == "cancelled");
    CHECK(r.files.empty());
  }
  SUBCASE("an existing file without force is untouched") {
    const ExportOptions o = cpuOptions(dir, EngineTarget::OpenGL, 8);
    const std::string existing = plannedImageFiles(o, safeFileStem(style.name), CubeLayout::Faces, ImageFormat::Exr)[3];
    std::ofstream(existing) << "precious";
    const ExportResult r = exportSky(style, o);
    // The error names the option, and each front end says it in its own words.
    REQUIRE(r.error);
    CHECK(r.error->option == ExportOption::Overwrite);
    CHECK(r.error->subject == existing);
    CHECK(cliError(r) == existing + ": exists (use --force to overwrite)");
    CHECK(describeExportError(*r.error, {"layout", "size", "tick the box"}) == existing + ": exists (tick the box)");
    std::ifstream in(existing);
    std::string content;
    in >> content;
    CHECK(content == "precious");
    CHECK(filesIn(dir.path) == std::vector<std::string>{fs::path(existing).filename().string()});
    return;
  }
  SUBCASE("a layout the target does not load") {
    ExportOptions o = cpuOptions(dir, EngineTarget::Unreal, 8);
    o.layout = CubeLayout::Faces;
    const ExportResult r = exportSky(style, o);
    REQUIRE(r.error);
    CHECK(r.error->option == ExportOption::Layout);
    CHECK(cliError(r) == "--layout faces: Unreal Engine loads equirect");
    CHECK(describeExportError(*r.error, {"Layout", "Size", ""}) == "Layout faces: Unreal Engine loads equirect");
  }
  SUBCASE("a size out of range") {
    ExportOptions o = cpuOptions(dir, EngineTarget::OpenGL, 0);
    const ExportResult r = exportSky(style, o);
    REQUIRE(r.error);
    CHECK(r.error->option == ExportOption::Size);
    CHECK(cliError(r) == "--size: expected a face size in [1, 16384], got 0");
    CHECK(describeExportError(*r.error, {"Layout", "Size", ""}) == "Size: expected a face size in [1, 16384], got 0");
  }
  CHECK(filesIn(dir.path).empty());
}


// The sidecar's irradiance SH: the exported radiance projected onto three.js's SH
// basis with exact texel solid angles, against a brute-force projection of the CPU evaluator's
// radiance over 20000 Fibonacci directions; for a cube and a panorama export.
TEST_CASE("the sidecar's irradiance SH matches a brute-force projection of the sky") {
  Style style = loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/styles/earth-sunset.json").style.value();
  style.sun.disk.visible = false;  // a disk is a few texels: no quadrature of directions resolves it
  style.render.model = ModelTier::ONeil;
  const SkyEvaluator sky(style);
  std::array<glm::dvec3, 9> want{};
  const int n = 20000;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double y = 1.0 - 2.0 * (k + 0.5) / n, r = std::sqrt(1.0 - y * y);
    const glm::dvec3 d(std::cos(golden * k) * r, y, std::sin(golden * k) * r);
    const std::array<double, 9> basis = shBasis(d);
    const glm::dvec3 L = sky.radiance(d);
    for (int i = 0; i < 9; ++i) want[size_t(i)] += L * (basis[size_t(i)] * 4.0 * 3.14159265358979323846 / n);
  }
  for (CubeLayout layout : {CubeLayout::Faces, CubeLayout::Equirect}) {
    CAPTURE(int(layout));
    TempDir dir;
    ExportOptions o = cpuOptions(dir, EngineTarget::ThreeJs, 64);
    o.layout = layout;
    const ExportResult r = exportOk(style, o);
    std::ifstream in(r.files.back());
    const nlohmann::json side = nlohmann::json::parse(in);
    const nlohmann::json& sh = side.at("irradianceSH");
    CHECK(sh.at("solidAngle").get<double>() == doctest::Approx(4.0 * 3.14159265358979323846).epsilon(1e-9));
    CHECK(sh.at("includesSunDisk").get<bool>() == false);
    const double scale = glm::length(want[0]);
    for (int i = 0; i < 9; ++i)
      for (int c = 0; c < 3; ++c) {
        CAPTURE(i);
        CAPTURE(c);
        const double got = sh.at("coefficients").at(size_t(i)).at(size_t(c)).get<double>();
        CHECK(std::abs(got - want[size_t(i)][c]) <= 0.005 * scale);
      }
  }
}

// Helpers shared by the export suites (test_export.cpp, test_engines.cpp).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <glm/glm.hpp>

#include "sky_core/camera.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"
#include "sky_export/exporter.h"
#include "sky_export/image_io.h"
#include "sky_export/targets.h"

namespace sky::exporttest {

namespace fs = std::filesystem;

inline constexpr double kPi = 3.14159265358979323846;

// A fresh folder under the system's temporary folder, removed with everything in it.
struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = fs::temp_directory_path() /
           ("aoas-export-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
};

// The default style with the sun where a test wants it and a disk wide enough for a coarse
// image's texel centres to fall inside it.
// An export's error as the command line says it ("" on success).
inline std::string cliError(const ExportResult& r) {
  return r.error ? describeExportError(*r.error, kCommandLineWords) : std::string();
}

inline Style sunStyle(double azimuthDeg, double elevationDeg, double diskRadiusDeg = 2.0) {
  Style s = defaultStyle();
  s.sun.azimuthDeg = azimuthDeg;
  s.sun.elevationDeg = elevationDeg;
  s.sun.disk.angularRadiusDeg = diskRadiusDeg;
  return s;
}

inline glm::dvec3 texel(const RgbImage& img, int x, int y) {
  const size_t i = (size_t(y) * size_t(img.width) + size_t(x)) * 3;
  return {img.pixels[i], img.pixels[i + 1], img.pixels[i + 2]};
}

inline double luminance(const glm::dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

inline double maxAbs(const glm::dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// Direction through texel centre (s, t) of a square view, in double (projection.glsl's formula).
inline glm::dvec3 faceDir(const ViewBasis& b, double s, double t) {
  return glm::normalize(b.forward + b.right * (2.0 * s - 1.0) + b.down * (2.0 * t - 1.0));
}

inline RgbImage readBack(const std::string& path, std::string* styleJson = nullptr) {
  RgbImage img;
  const std::string error = readImage(path, img, styleJson);
  REQUIRE_MESSAGE(error.empty(), error);
  return img;
}

struct Brightest {
  int file = -1, x = -1, y = -1;
  double value = -1;
};

inline Brightest brightest(const std::vector<RgbImage>& images) {
  Brightest b;
  for (size_t f = 0; f < images.size(); ++f)
    for (int y = 0; y < images[f].height; ++y)
      for (int x = 0; x < images[f].width; ++x) {
        const double l = luminance(texel(images[f], x, y));
        if (l > b.value) b = {int(f), x, y, l};
      }
  return b;
}

inline std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

inline ExportOptions cpuOptions(const TempDir& dir, EngineTarget target, int size) {
  ExportOptions o;
  o.outputDir = dir.str();
  o.size = size;
  o.target = target;
  o.backend = Backend::Cpu;
  o.format = ImageFormat::Exr;
  o.exrFloat = true;  // exact values: the orientation tests compare texels, not precision
  return o;
}

inline ExportResult exportOk(const Style& style, const ExportOptions& o) {
  ExportResult r = exportSky(style, o);
  REQUIRE_MESSAGE(r.ok(), r.error);
  return r;
}

// The images an export wrote (the files list less the sidecar), read back.
inline std::vector<RgbImage> readImages(const ExportResult& r) {
  std::vector<RgbImage> images;
  for (const std::string& f : r.files)
    if (f.size() < 10 || f.substr(f.size() - 10) != ".aoas.json") images.push_back(readBack(f));
  return images;
}

inline const EngineTarget kAllTargets[] = {EngineTarget::OpenGL, EngineTarget::Unity,   EngineTarget::Unreal,
                                    EngineTarget::Godot,  EngineTarget::ThreeJs, EngineTarget::Babylon,
                                    EngineTarget::Blender};

inline bool supports(EngineTarget target, CubeLayout layout) {
  const auto& l = targetConvention(target).layouts;
  return std::find(l.begin(), l.end(), layout) != l.end();
}

inline std::vector<fs::path> presetFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(AOAS_SOURCE_DIR) / "styles")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".json" && name.find(".schema.") == std::string::npos) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline Style loadPreset(const fs::path& path) {
  StyleLoadResult r = loadStyleFile(path.string());
  std::string errors;
  for (const auto& e : r.errors) errors += e + "\n";
  REQUIRE_MESSAGE(r.ok(), errors);
  return *r.style;
}

// Directions all over the sphere (a Fibonacci lattice) plus the axes, the 12 edge midpoints
// and the 8 corners of the cube, where the face choice is a tie.
inline std::vector<glm::dvec3> sphereDirections(int n) {
  std::vector<glm::dvec3> dirs;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - y * y);
    dirs.push_back({r * std::cos(golden * i), y, r * std::sin(golden * i)});
  }
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) dirs.push_back(glm::normalize(glm::dvec3(x, y, z)));
  return dirs;
}

// The default style with a cumulus layer of this coverage and density.
inline Style cumulusLayerStyle(double coverage, double density) {
  Style style = defaultStyle();
  style.clouds.projection = CloudProjection::Layer;
  style.clouds.type = CloudType::Cumulus;
  style.clouds.coverage = coverage;
  style.clouds.density = density;
  return style;
}

}  // namespace sky::exporttest

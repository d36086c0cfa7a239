#include "sky_export/exporter.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "sky_core/reference.h"
#include "sky_core/sky_params.h"
#include "sky_core/staged_write.h"
#include "sky_core/style_json.h"
#include "sky_export/image_io.h"
#include "sky_export/irradiance_sh.h"

namespace sky {
namespace {

namespace fs = std::filesystem;

nlohmann::ordered_json vec3Json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

size_t layoutPixels(CubeLayout layout, int n) {
  const size_t face = size_t(n) * size_t(n);
  switch (layout) {
    case CubeLayout::Faces: return face;  // one face at a time
    case CubeLayout::Strip: return 6 * face;
    case CubeLayout::Cross: return 12 * face;
    case CubeLayout::Equirect: return 2 * face;
  }
  return face;
}

// Copies a face into a layout image at cell (cx, cy) of size n.
void paste(RgbImage& dst, const RgbImage& face, int cx, int cy) {
  const int n = face.width;
  for (int y = 0; y < n; ++y)
    std::memcpy(&dst.pixels[(size_t(cy * n + y) * dst.width + size_t(cx) * n) * 3], &face.pixels[size_t(y) * n * 3],
                size_t(n) * 3 * sizeof(float));
}

std::string faceFileName(const std::string& stem, const TargetConvention& t, int face, ImageFormat format) {
  std::string name = stem + "_" + kFaceIds[size_t(face)];
  if (!t.faceSlots[size_t(face)].empty()) name += "_" + t.faceSlots[size_t(face)];
  return name + fileExtension(format);
}

}  // namespace

std::string safeFileStem(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '_') out += char(c);
    else if (c == ' ' || c == '.') out += '-';
    if (out.size() >= 64) break;
  }
  while (!out.empty() && (out.front() == '-' || out.front() == '.')) out.erase(out.begin());
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "sky" : out;
}

std::vector<std::string> plannedImageFiles(const ExportOptions& options, const std::string& stem, CubeLayout layout,
                                           ImageFormat format) {
  const TargetConvention& t = targetConvention(options.target);
  const fs::path dir(options.outputDir);
  std::vector<std::string> files;
  if (layout == CubeLayout::Faces) {
    for (int f = 0; f < 6; ++f) files.push_back((dir / faceFileName(stem, t, f, format)).string());
  } else {
    files.push_back((dir / (stem + "_" + toString(layout) + fileExtension(format))).string());
  }
  return files;
}

GroundSun groundSun(const Style& style) {
  const dbl::SkyParams p = makeSkyParams(style, ModelTier::Reference);
  const glm::dvec3 up(0, 1, 0);
  const glm::dvec3 E = p.sunIlluminance * referenceSunTransmittance(p, p.viewerAltitude, glm::dot(p.sunDirection, up));
  const double intensity = std::max({E.x, E.y, E.z});
  return {p.sunDirection, intensity > 0 ? E / intensity : glm::dvec3(0.0), intensity};
}

namespace {

// What an export will write, settled before anything is rendered: the target's layout and format
// (checked against what the engine loads), the size (against the limits), the output folder (made
// if missing, and what was made, to take back on failure), and the files' paths.
struct ExportPlan {
  const TargetConvention* target = nullptr;
  CubeLayout layout = CubeLayout::Faces;
  ImageFormat format = ImageFormat::Exr;
  fs::path dir;
  std::vector<std::string> images;  // in the order they are written
  std::string sidecar;
  std::vector<fs::path> madeFolders;  // the folders this export created, deepest last
  // Computed once, for the images' metadata and the sidecar alike.
  nlohmann::ordered_json styleJson;  // styleToJson(style)
  GroundSun sun{};                   // groundSun(style)
};

// Takes back the folders an export made (only those still empty).
void removeMadeFolders(std::vector<fs::path>& made) {
  std::error_code ignored;
  for (auto it = made.rbegin(); it != made.rend(); ++it) fs::remove(*it, ignored);
  made.clear();
}

ExportError optionError(ExportOption option, std::string subject, std::string reason) {
  return {option, std::move(subject), std::move(reason)};
}
ExportError plainError(std::string reason) { return {ExportOption::None, "", std::move(reason)}; }
ExportError fileError(const std::string& path, std::string reason) { return {ExportOption::None, path, std::move(reason)}; }

// The plan, or the reason it cannot be made (then nothing is left on disk).
std::optional<ExportError> planExport(const Style& style, const ExportOptions& options, ExportPlan& plan) {
  const TargetConvention& target = targetConvention(options.target);
  plan.target = &target;
  plan.layout = options.layout.value_or(target.defaultLayout);
  plan.format = options.format.value_or(target.defaultFormat);
  // Arguments first, before anything is rendered or written.
  if (std::find(target.layouts.begin(), target.layouts.end(), plan.layout) == target.layouts.end()) {
    std::string supported;
    for (CubeLayout l : target.layouts) supported += (supported.empty() ? "" : ", ") + std::string(toString(l));
    return optionError(ExportOption::Layout, toString(plan.layout),
                       target.displayName + " loads " + supported +
                           (target.layoutsWhy.empty() ? "" : " (" + target.layoutsWhy + ")"));
  }
  if (options.size < 1 || options.size > kMaxExportSize)
    return optionError(ExportOption::Size, "",
                       "expected a face size in [1, " + std::to_string(kMaxExportSize) + "], got " +
                           std::to_string(options.size));
  if (layoutPixels(plan.layout, options.size) * 3 * sizeof(float) > kMaxExportBytes)
    return optionError(ExportOption::Size, std::to_string(options.size),
                       std::string("a ") + toString(plan.layout) + " image would need " +
                           std::to_string(layoutPixels(plan.layout, options.size) * 12 >> 20) + " MiB (at most " +
                           std::to_string(kMaxExportBytes >> 20) + " MiB)");
  std::error_code ec;
  plan.dir = fs::path(options.outputDir.empty() ? "." : options.outputDir);
  // A missing output folder is made, as mkdir -p would; only what cannot be made is refused.
  // It is made last among the checks below that need nothing on disk, so a refused export
  // leaves no folder behind either.
  if (!fs::exists(plan.dir, ec)) {
    for (fs::path p = fs::absolute(plan.dir, ec); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
      plan.madeFolders.insert(plan.madeFolders.begin(), p);
      if (p == p.parent_path()) break;
    }
    fs::create_directories(plan.dir, ec);
    if (ec) return fileError(options.outputDir, "cannot create the output folder: " + ec.message());
  }
  if (!fs::is_directory(plan.dir, ec)) return fileError(options.outputDir, "is not a folder");
  if (::access(plan.dir.c_str(), W_OK) != 0)
    return fileError(options.outputDir, std::string("output folder is not writable: ") + std::strerror(errno));

  const std::string stem = safeFileStem(options.baseName.empty() ? style.name : options.baseName);
  plan.images = plannedImageFiles(options, stem, plan.layout, plan.format);
  plan.sidecar = (plan.dir / (stem + ".aoas.json")).string();
  if (!options.force) {
    for (const std::string& f : plan.images)
      if (fs::exists(f, ec)) return optionError(ExportOption::Overwrite, f, "exists");
    if (fs::exists(plan.sidecar, ec)) return optionError(ExportOption::Overwrite, plan.sidecar, "exists");
  }
  // Not even --force replaces a folder: found now, before anything is written, rather than
  // by the last renames after others have already replaced their files.
  for (const std::string& f : plan.images)
    if (fs::is_directory(f, ec)) return fileError(f, "is a folder");
  if (fs::is_directory(plan.sidecar, ec)) return fileError(plan.sidecar, "is a folder");
  plan.styleJson = styleToJson(style);
  plan.sun = groundSun(style);
  return std::nullopt;
}

// The renderer: the GPU if asked and possible, else the CPU with a warning.
std::unique_ptr<SkyRenderer> chooseRenderer(const Style& style, const ExportOptions& options,
                                            std::vector<std::string>& warnings) {
  std::unique_ptr<SkyRenderer> renderer;
  if (options.backend == Backend::Gpu) {
    std::string why;
    renderer = makeGpuRenderer(style, options.model, &why);
    if (!renderer) warnings.push_back("no GPU renderer (" + why + "); rendering on the CPU instead");
  }
  if (!renderer) renderer = makeCpuRenderer(style, options.model, options.threads);
  return renderer;
}

// The images' metadata: the style, the target and the layout.
ImageWriteOptions imageWriteOptions(const Style& style, const ExportOptions& options, const ExportPlan& plan) {
  ImageWriteOptions o;
  o.tonemap = style.tonemap;
  o.exrHalf = !options.exrFloat;
  o.png16 = options.png16;
  o.styleJson = serializeStyleJson(plan.styleJson);
  o.attributes = {{"aoas:target", toString(options.target)}, {"aoas:layout", toString(plan.layout)}};
  // OpenEXR's standard envmap attribute (ImfEnvmapAttribute; OpenImageIO writes it from
  // "textureformat"): only for what matches OpenEXR's own layouts. Our lat-long is
  // OpenEXR's (centre +Z) after the target's yaw; strips and crosses are not OpenEXR's cube
  // (N x 6N, its own face orientation), so they carry no envmap claim.
  if (plan.layout == CubeLayout::Equirect && plan.format == ImageFormat::Exr)
    o.attributes.emplace_back("textureformat", "LatLong Environment");
  return o;
}

// An export's files, each written under a staged name in the output folder and renamed into
// place only when the whole set is done (sky_core/staged_write.h: each file checked to its last
// byte and flushed): a failed or cancelled export leaves no image behind and never touches an
// existing file.
class StagedFiles {
 public:
  ~StagedFiles() { abandon(); }
  // Stages `bytes` for `path`; "" or "PATH: cannot write: why".
  std::string stage(const std::string& path, std::string_view bytes) {
    std::string temp;
    if (const std::string reason = stageFile(path, bytes, &temp); !reason.empty()) return path + ": cannot write: " + reason;
    staged_.emplace_back(temp, path);
    return "";
  }
  // Renames every staged file into place, in order; on a failure takes back those renamed where
  // no file was before, and says which failed. `committed` receives the final paths.
  std::string commit(std::vector<std::string>& committed) {
    std::error_code ec;
    std::vector<std::string> created;  // renamed into place where no file was before
    for (size_t i = 0; i < staged_.size(); ++i) {
      const auto& [temp, final] = staged_[i];
      const bool existed = fs::exists(final, ec);
      if (const std::string reason = commitStagedFile(temp, final); !reason.empty()) {
        for (size_t j = i; j < staged_.size(); ++j) abandonStagedFile(staged_[j].first);
        staged_.clear();
        for (const std::string& f : created) fs::remove(f, ec);  // no partial set is left behind
        committed.clear();
        return final + ": cannot write: " + reason;
      }
      if (!existed) created.push_back(final);
      committed.push_back(final);
    }
    staged_.clear();
    return "";
  }
  void abandon() {
    for (const auto& [temp, final] : staged_) abandonStagedFile(temp);
    staged_.clear();
  }

 private:
  std::vector<std::pair<std::string, std::string>> staged_;  // (staged path, final path)
};

}  // namespace

namespace {

// The sidecar from the style's JSON and ground sun as the plan computed them.
nlohmann::ordered_json sidecarOf(const Style& style, const nlohmann::ordered_json& styleJson, const GroundSun& sun,
                                 const ExportOptions& options, CubeLayout layout, ImageFormat format,
                                 const std::vector<std::string>& images, const ShAccumulator& sh) {
  const TargetConvention& target = targetConvention(options.target);
  // The sidecar: the style, the conventions used, and the sun as the ground sees it.
  nlohmann::ordered_json side;
  side["format"] = "aoas-export";
  side["version"] = 2;  // 2: engineWorld and cubeLookup replace frame.engineToStyle
  side["target"] = toString(options.target);
  side["engine"] = target.displayName;
  side["layout"] = toString(layout);
  side["imageFormat"] = toString(format);
  side["encoding"] = format == ImageFormat::Png ? "sRGB, tone-mapped (style.tonemap), dithered" : "linear radiance";
  side["faceSize"] = options.size;
  side["model"] = toString(options.model.value_or(style.render.model));
  const glm::dmat3 world = target.worldToStyle, cube = cubeToStyle(target);
  side["frame"] = {{"handedness", "right"}, {"up", "+Y"}, {"forward", "-Z (azimuth 0)"}, {"azimuth90", "+X"}};
  // The engine's world (where its lights and cameras live) and its cube sampling are two facts.
  side["engineWorld"] = {{"axes", target.worldAxes},
                         {"engineAxesInStyle", {{"X", vec3Json(world[0])}, {"Y", vec3Json(world[1])}, {"Z", vec3Json(world[2])}}}};
  if (layout != CubeLayout::Equirect)
    side["cubeLookup"] = {{"note", "each face is the OpenGL face (major axis, sc, tc) of these axes, given in the style frame"},
                          {"lookupAxesInStyle", {{"X", vec3Json(cube[0])}, {"Y", vec3Json(cube[1])}, {"Z", vec3Json(cube[2])}}}};
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (size_t i = 0; i < images.size(); ++i) {
    nlohmann::ordered_json f;
    f["file"] = fs::path(images[i]).filename().string();
    if (layout == CubeLayout::Faces) {
      const ViewBasis b = targetFaceBasis(target, int(i));
      f["face"] = kFaceAxes[i];
      if (!target.faceSlots[i].empty()) f["slot"] = target.faceSlots[i];
      f["forward"] = vec3Json(b.forward);
      f["right"] = vec3Json(b.right);
      f["down"] = vec3Json(b.down);
    }
    files.push_back(f);
  }
  side["files"] = files;
  if (layout == CubeLayout::Equirect)
    side["equirect"] = {{"yawDeg", panoramaYawRadians(target) * 180.0 / 3.14159265358979323846},
                        {"centreColumn", panoramaCentreInStyle(target) + " (style frame)"},
                        {"convention", "top row = +90 deg latitude; longitude = pi (1 - 2u) + yaw; "
                                       "direction = (sin lon cos lat, sin lat, cos lon cos lat)"}};
  if (layout == CubeLayout::Cross) side["cross"] = "4x3: row 0 [. +Y . .], row 1 [-X +Z +X -Z], row 2 [. -Y . .]";
  if (layout == CubeLayout::Strip) side["strip"] = "6x1: +X -X +Y -Y +Z -Z";
  side["sun"] = {{"direction", vec3Json(sun.direction)},
                 {"directionEngine", vec3Json(styleToWorld(target) * sun.direction)},
                 {"directionEngineAxes", target.worldAxes},
                 {"color", vec3Json(sun.color)},
                 {"intensity", sun.intensity},
                 {"note", "towards the sun; sunlight reaching the viewer through the atmosphere, linear, in the sky's units"}};
  {
    nlohmann::ordered_json coefficients = nlohmann::ordered_json::array();
    for (const glm::dvec3& c : sh.coefficients) coefficients.push_back(vec3Json(c));
    side["irradianceSH"] = {
        {"form", "three.js SphericalHarmonics3, as LightProbe.sh takes it: the exported radiance projected onto three's "
                 "real SH basis up to l = 2 (sum of L Y_i dOmega), order Y00, Y1-1 (y), Y10 (z), Y11 (x), Y2-2 (xy), "
                 "Y2-1 (yz), Y20 (3z^2 - 1), Y21 (xz), Y22 (x^2 - y^2) with three's constants 0.282095, 0.488603, "
                 "1.092548, 0.315392, 0.546274; three's LightProbe applies the irradiance convolution (pi, 2pi/3, pi/4) itself"},
        {"frame", "style frame = three.js world axes (+Y up, azimuth 0 = -Z, azimuth 90 = +X)"},
        {"units", "linear radiance in the sky's units (before any tone mapping), integrated with each texel's exact solid angle"},
        {"includesSunDisk", style.sun.disk.visible && style.sun.disk.intensity > 0.0},
        {"solidAngle", sh.solidAngle},
        {"otherEngines", "Babylon's SphericalHarmonics and Filament's irradiance SH use other conventions (Babylon: its "
                         "own basis signs and a pre-applied convolution; Filament: pre-convolved and divided by pi): "
                         "convert before use"},
        {"coefficients", coefficients}};
  }
  side["howToLoad"] = target.howToLoad;
  side["style"] = styleJson;
  return side;
}

}  // namespace

nlohmann::ordered_json buildSidecar(const Style& style, const ExportOptions& options, CubeLayout layout,
                                    ImageFormat format, const std::vector<std::string>& images, const ShAccumulator& sh) {
  return sidecarOf(style, styleToJson(style), groundSun(style), options, layout, format, images, sh);
}

std::string describeExportError(const ExportError& error, const ExportOptionWords& words) {
  switch (error.option) {
    case ExportOption::Layout: return words.layout + " " + error.subject + ": " + error.reason;
    case ExportOption::Size:
      return words.size + (error.subject.empty() ? "" : " " + error.subject) + ": " + error.reason;
    case ExportOption::Overwrite: return error.subject + ": " + error.reason + " (" + words.overwrite + ")";
    case ExportOption::None: break;
  }
  return error.subject.empty() ? error.reason : error.subject + ": " + error.reason;
}

// The stages: the plan (checks, folder, names), the renderer, the layout rendered and its images
// staged (their radiance summed into the irradiance SH as they go), the sidecar built and staged,
// then the whole set committed. Any failure takes back what was staged and the folders made.
ExportResult exportSky(const Style& style, const ExportOptions& options,
                       const std::function<void(const ExportProgress&)>& progress, const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  ExportResult result;
  ExportPlan plan;
  StagedFiles staged;
  auto fail = [&](ExportError error) {
    staged.abandon();
    removeMadeFolders(plan.madeFolders);
    result.error = std::move(error);
    result.files.clear();
    return result;
  };
  if (std::optional<ExportError> error = planExport(style, options, plan)) return fail(std::move(*error));
  const TargetConvention& target = *plan.target;

  const std::unique_ptr<SkyRenderer> renderer = chooseRenderer(style, options, result.warnings);
  result.backendDescription = renderer->description();
  const int widest = plan.layout == CubeLayout::Equirect ? 2 * options.size : options.size;
  if (widest > renderer->maxImageSize())
    return fail(optionError(ExportOption::Size, std::to_string(options.size),
                            "the renderer draws at most " + std::to_string(renderer->maxImageSize()) +
                                " pixels across (" + renderer->description() + ")"));

  const ImageWriteOptions writeOptions = imageWriteOptions(style, options, plan);
  const int renders = plan.layout == CubeLayout::Equirect ? 1 : 6;
  int rendered = 0;
  auto report = [&](double within, const std::string& stage) {
    if (progress) progress({std::min(1.0, (rendered + within) / (renders + 1.0)), stage});
  };
  auto cancelled = [&] { return cancel && cancel->load(); };
  size_t clamped = 0;
  // Encodes an image and stages it; "" or the reason.
  auto write = [&](const std::string& path, RgbImage& image) -> std::string {
    report(0.0, "writing " + fs::path(path).filename().string());
    ImageWriteReport rep;
    std::vector<unsigned char> bytes;
    if (std::string error = encodeImage(path, image, writeOptions, bytes, &rep); !error.empty()) return error;
    clamped += rep.clampedToHalf;
    return staged.stage(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  };

  ShAccumulator sh;  // the exported radiance, for the sidecar's irradiance
  if (plan.layout == CubeLayout::Equirect) {
    RgbImage pano = renderer->renderEquirect(2 * options.size, options.size, panoramaYawRadians(target),
                                             [&](double f) { report(f, "rendering the panorama"); });
    rendered = 1;
    if (cancelled()) return fail(plainError("cancelled"));
    if (pano.pixels.empty()) return fail(plainError(renderer->lastError()));
    accumulateShEquirect(sh, pano, panoramaYawRadians(target));
    if (std::string error = write(plan.images[0], pano); !error.empty()) return fail(plainError(std::move(error)));
  } else {
    RgbImage assembled;
    if (plan.layout == CubeLayout::Strip) assembled = {6 * options.size, options.size, {}};
    if (plan.layout == CubeLayout::Cross) assembled = {4 * options.size, 3 * options.size, {}};
    if (plan.layout != CubeLayout::Faces) assembled.pixels.assign(size_t(assembled.width) * assembled.height * 3, 0.0f);
    for (int face = 0; face < 6; ++face) {
      if (cancelled()) return fail(plainError("cancelled"));
      const std::string rendering = std::string("rendering ") + kFaceAxes[size_t(face)];
      RgbImage img = renderer->renderView(targetFaceBasis(target, face), options.size, options.size,
                                          [&](double f) { report(f, rendering); });
      ++rendered;
      if (img.pixels.empty()) return fail(plainError(renderer->lastError()));
      accumulateSh(sh, img, targetFaceBasis(target, face));  // before writing: PNG tone-maps
      if (plan.layout == CubeLayout::Faces) {
        // Streamed: one face in memory at a time.
        if (std::string error = write(plan.images[size_t(face)], img); !error.empty()) return fail(plainError(std::move(error)));
      } else if (plan.layout == CubeLayout::Strip) {
        paste(assembled, img, face, 0);
      } else {
        for (int cy = 0; cy < 3; ++cy)
          for (int cx = 0; cx < 4; ++cx)
            if (kCrossCells[cy][cx] == face) paste(assembled, img, cx, cy);
      }
    }
    if (plan.layout != CubeLayout::Faces)
      if (std::string error = write(plan.images[0], assembled); !error.empty()) return fail(plainError(std::move(error)));
  }
  if (clamped > 0)
    result.warnings.push_back(std::to_string(clamped) +
                              " values above 65504 were clamped to fit half float (the sun disk?); use --exr-float");

  const nlohmann::ordered_json side =
      sidecarOf(style, plan.styleJson, plan.sun, options, plan.layout, plan.format, plan.images, sh);
  if (std::string error = staged.stage(plan.sidecar, side.dump(2) + "\n"); !error.empty()) return fail(plainError(std::move(error)));
  if (cancelled()) return fail(plainError("cancelled"));
  if (std::string error = staged.commit(result.files); !error.empty()) return fail(plainError(std::move(error)));
  if (progress) progress({1.0, "done"});
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace sky

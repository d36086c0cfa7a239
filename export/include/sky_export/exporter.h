// `aoas export` as a library call: render a style as the files an engine loads (cube
// faces, a 6x1 strip, a horizontal cross or a 2:1 equirect; EXR, HDR or PNG), with the
// engine's orientation and naming, the style in every image's metadata and a sidecar
// <name>.aoas.json beside them. An error names the option it is about, so that the CLI and the
// editor each say it in their own words.
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sky_core/style.h"
#include "sky_export/irradiance_sh.h"
#include "sky_export/renderer.h"
#include "sky_export/targets.h"

namespace sky {

struct ExportOptions {
  std::string outputDir = ".";
  std::string baseName;                 // "" = derived from the style's name, made safe
  int size = 1024;                      // face edge, or the panorama's height (width = 2 x size)
  EngineTarget target = EngineTarget::OpenGL;
  std::optional<CubeLayout> layout;     // default: the target's
  std::optional<ImageFormat> format;    // default: the target's
  Backend backend = Backend::Gpu;       // falls back to the CPU (with a warning) without GL
  std::optional<ModelTier> model;       // default: the style's
  bool force = false;                   // overwrite existing files
  bool exrFloat = false;                // full float EXR instead of half
  bool png16 = false;                   // 16-bit PNG
  unsigned threads = 0;                 // CPU backend threads (0 = all cores)
};

struct ExportProgress {
  double fraction = 0.0;                // of the whole export
  std::string stage;                    // "rendering +X", "writing sky_px.exr", ...
};

// The option an export error is about (None: the output folder, a file, the renderer).
enum class ExportOption { None, Layout, Size, Overwrite };

struct ExportError {
  ExportOption option = ExportOption::None;
  std::string subject;  // the option's value ("20000", "faces") or the file concerned; may be empty
  std::string reason;   // "exists", "expected a face size in [1, 16384], got 0"
};

// A front end's words for the options: the CLI's flags, the editor's controls.
struct ExportOptionWords {
  std::string layout;     // "--layout"
  std::string size;       // "--size"
  std::string overwrite;  // what to do about a file that exists: "use --force to overwrite"
};
inline const ExportOptionWords kCommandLineWords{"--layout", "--size", "use --force to overwrite"};

// One line: "--size 20000: a cross image would need ...", "sky_px.exr: exists (use --force ...)".
std::string describeExportError(const ExportError& error, const ExportOptionWords& words);

struct ExportResult {
  std::optional<ExportError> error;     // absent on success
  std::vector<std::string> files;       // written (images, then the sidecar)
  std::vector<std::string> warnings;
  std::string backendDescription;
  double seconds = 0.0;
  bool ok() const { return !error.has_value(); }
};

// Limits on the size: at least 1, at most 16384 and what the backend supports, and the
// layout's image may not need more than kMaxExportBytes of memory.
inline constexpr int kMaxExportSize = 16384;
inline constexpr size_t kMaxExportBytes = size_t(6) << 30;

// A file-name stem that cannot leave the output folder: [A-Za-z0-9._-] only, no leading
// dot, at most 64 characters, "sky" when nothing is left.
std::string safeFileStem(const std::string& name);

// The image files an export would write (full paths), in order, and the sidecar's path.
std::vector<std::string> plannedImageFiles(const ExportOptions& options, const std::string& stem, CubeLayout layout,
                                           ImageFormat format);

// cancel, if set, is polled between stages; a cancelled export removes what it wrote.
ExportResult exportSky(const Style& style, const ExportOptions& options,
                       const std::function<void(const ExportProgress&)>& progress = {},
                       const std::atomic<bool>* cancel = nullptr);

// The sidecar <name>.aoas.json of an export of `style` with `options` in `layout` and `format`:
// the files it wrote (`images`, in order), its conventions, the sun as the ground sees it and the
// exported radiance's irradiance SH (`sh`). Needs no renderer and writes nothing.
nlohmann::ordered_json buildSidecar(const Style& style, const ExportOptions& options, CubeLayout layout,
                                    ImageFormat format, const std::vector<std::string>& images, const ShAccumulator& sh);

// The sun as the ground sees it (for engines to match their sun light to the sky):
// direction (style frame), colour (normalised so its largest channel is 1) and intensity
// (that largest channel of E * transmittance).
struct GroundSun {
  glm::dvec3 direction;
  glm::dvec3 color;
  double intensity;
};
GroundSun groundSun(const Style& style);

}  // namespace sky

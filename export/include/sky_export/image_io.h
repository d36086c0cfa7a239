// Writing images through OpenImageIO. HDR formats (.exr, .hdr) hold linear radiance;
// .png is tone-mapped (the style's exposure and operator), sRGB-encoded and dithered
// against banding, in 8 or 16 bits. Files are written to a temporary name beside the
// target and renamed, so a failed write never leaves a truncated file or destroys an
// existing one.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "sky_core/camera.h"
#include "sky_core/style.h"

namespace sky {

struct ImageWriteOptions {
  Tonemap tonemap;              // for .png
  bool exrHalf = true;          // .exr: half float (values above 65504 are clamped) or float
  bool png16 = false;           // .png: 16 bits per channel instead of 8
  std::string styleJson;        // stored as the "aoas:style" attribute (and ImageDescription) when set
  std::vector<std::pair<std::string, std::string>> attributes;  // more string metadata
};

struct ImageWriteReport {
  size_t clampedToHalf = 0;     // values above half float's 65504, clamped
  size_t nonFinite = 0;         // NaN/Inf values: the write is refused (the model never produces them)
  size_t firstNonFinite = 0;    // the first such value's pixel (row-major)
};

// Writes `image` to `path` (format from the extension: .exr, .hdr, .png) through the staged
// write (sky_core/staged_write.h): all of it or nothing, "PATH: cannot write: REASON". The image's
// values are sanitised in place (negative -> 0, half range) so that no second copy is made;
// an image holding a NaN or Inf is refused (nothing written). Returns "" on success, else one line naming the path and the reason.
std::string writeImage(const std::string& path, RgbImage& image, const ImageWriteOptions& options,
                       ImageWriteReport* report = nullptr);

// The date an image's header carries (OIIO's DateTime, OpenEXR's capDate), "YYYY:MM:DD HH:MM:SS"
// in UTC: the time the SOURCE_DATE_EPOCH environment variable names (seconds since 1970, the
// reproducible-builds convention), else "" (no date; also when it is set to nothing), so that an export is the same bytes every
// time. A malformed SOURCE_DATE_EPOCH sets *error and returns "" (the image is then refused).
std::string imageDateTime(std::string* error = nullptr);

// writeImage's first half: the file's bytes in memory (the format from path's extension), for
// a caller that stages a set of files itself (sky_core/staged_write.h). Same messages.
std::string encodeImage(const std::string& path, RgbImage& image, const ImageWriteOptions& options,
                        std::vector<unsigned char>& bytes, ImageWriteReport* report = nullptr);

// Reads an image back as RGB floats (tests, tools): the stored values — linear radiance
// for .exr/.hdr, the sRGB-encoded, tone-mapped values in [0, 1] for .png. Returns "" on
// success; styleJson, if given, receives the "aoas:style" metadata (none in .hdr files).
std::string readImage(const std::string& path, RgbImage& image, std::string* styleJson = nullptr);

}  // namespace sky

// Writing images through OpenImageIO. HDR formats (.exr, .hdr) hold linear radiance;
// .png is tone-mapped (the style's exposure and operator) and sRGB-encoded.
// Files are written to a temporary name beside the target and renamed, so a failed
// write never leaves a truncated file or destroys an existing one.
#pragma once

#include <string>

#include "sky_core/camera.h"
#include "sky_core/style.h"

namespace sky {

struct ImageWriteOptions {
  Tonemap tonemap;              // for LDR formats
  bool exrHalf = true;          // .exr: half float (clamped to 65504) or full float
  std::string styleJson;        // stored in the image's metadata when not empty
};

// Returns an empty string on success, else a message naming the path and the reason.
std::string writeImage(const std::string& path, const RgbImage& image, const ImageWriteOptions& options);

}  // namespace sky

#include "sky_export/image_io.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <unistd.h>

#include "sky_core/model.h"
#include "sky_core/sky_params.h"

namespace sky {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

}  // namespace

std::string writeImage(const std::string& path, const RgbImage& image, const ImageWriteOptions& options) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".exr" && ext != ".hdr")
    return path + ": unsupported image extension \"" + ext + "\" (expected .png, .exr or .hdr)";
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != size_t(image.width) * size_t(image.height) * 3)
    return path + ": internal error: image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
           " has " + std::to_string(image.pixels.size()) + " values";

  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return path + ": output folder \"" + dir.string() + "\" does not exist";
  // The temporary keeps the real extension so that OpenImageIO picks the right writer.
  const fs::path temp = dir / (".tmp-" + std::to_string(::getpid()) + "-" + target.filename().string());

  OIIO::ImageSpec spec;
  std::vector<float> linear;
  std::vector<std::uint8_t> ldr;
  const void* data = nullptr;
  OIIO::TypeDesc dataType = OIIO::TypeDesc::FLOAT;
  if (ext == ".png") {
    spec = OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    ldr.resize(image.pixels.size());
    const float exposure = float(options.tonemap.exposure);
    const int op = toneOperatorId(options.tonemap.op);
    for (size_t i = 0; i < image.pixels.size(); i += 3) {
      const glm::vec3 c = gpu::tonemapToSrgb(glm::vec3(image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]),
                                             exposure, op);
      for (int k = 0; k < 3; ++k) ldr[i + k] = std::uint8_t(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
    }
    data = ldr.data();
    dataType = OIIO::TypeDesc::UINT8;
  } else {
    const bool half = ext == ".exr" && options.exrHalf;
    spec = OIIO::ImageSpec(image.width, image.height, 3, half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    linear = image.pixels;
    const float limit = half ? 65504.0f : 3.0e38f;
    for (float& v : linear) v = std::isfinite(v) ? std::clamp(v, 0.0f, limit) : 0.0f;
    data = linear.data();
    if (ext == ".exr") spec.attribute("compression", "zip");
  }
  if (!options.styleJson.empty()) spec.attribute("aoas:style", options.styleJson);
  spec.attribute("Software", "AOAS Sky Studio");

  auto out = OIIO::ImageOutput::create(temp.string());
  if (!out) return path + ": cannot create an image writer: " + OIIO::geterror();
  if (!out->open(temp.string(), spec)) {
    std::string err = out->geterror();
    fs::remove(temp, ec);
    return path + ": cannot write: " + err;
  }
  const bool ok = out->write_image(dataType, data);
  std::string err = ok ? std::string() : out->geterror();
  const bool closed = out->close();
  if (!ok || !closed) {
    if (err.empty()) err = out->geterror();
    fs::remove(temp, ec);
    return path + ": cannot write: " + err;
  }
  fs::rename(temp, target, ec);
  if (ec) {
    const std::string reason = ec.message();
    fs::remove(temp, ec);
    return path + ": cannot replace the file: " + reason;
  }
  return {};
}

}  // namespace sky

#include "sky_export/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <ctime>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <system_error>
#include <unistd.h>

#include "sky_core/model.h"
#include "sky_core/sky_params.h"
#include "sky_core/staged_write.h"

namespace sky {
namespace {

namespace fs = std::filesystem;

constexpr int kRowsPerChunk = 64;  // scanlines converted and written at a time (bounded memory)

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// Deterministic triangular-PDF dither in (-1, 1) LSB for texel (x, y), channel c: the
// difference of two uniform hashes. The same image always quantises the same way.
float ditherNoise(uint32_t x, uint32_t y, uint32_t c) {
  auto hash = [](uint32_t v) {
    v ^= v >> 16;
    v *= 0x7feb352dU;
    v ^= v >> 15;
    v *= 0x846ca68bU;
    v ^= v >> 16;
    return v;
  };
  const uint32_t seed = x * 0x9E3779B1U ^ (y * 0x85EBCA77U) ^ (c * 0xC2B2AE3DU);
  const float a = float(hash(seed) >> 8) * (1.0f / 16777216.0f);
  const float b = float(hash(seed ^ 0x68E31DA4U) >> 8) * (1.0f / 16777216.0f);
  return a - b;
}

}  // namespace

std::string imageDateTime(std::string* error) {
  if (error) error->clear();
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (!epoch || !*epoch) return "";  // unset, or set to nothing
  const std::string text = epoch;
  std::int64_t seconds = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seconds);
  std::tm utc{};
  const std::time_t t = std::time_t(seconds);
  if (ec != std::errc() || end != text.data() + text.size() || seconds < 0 ||
      seconds > std::int64_t(253402300799) || !gmtime_r(&t, &utc)) {
    if (error)
      *error = "SOURCE_DATE_EPOCH: expected a whole number of seconds since 1970-01-01 00:00 UTC, got \"" + text + "\"";
    return "";
  }
  char date[32];
  std::strftime(date, sizeof date, "%Y:%m:%d %H:%M:%S", &utc);
  return date;
}

std::string encodeImage(const std::string& path, RgbImage& image, const ImageWriteOptions& options,
                        std::vector<unsigned char>& bytes, ImageWriteReport* report) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".exr" && ext != ".hdr")
    return path + ": unsupported image extension \"" + ext + "\" (expected .png, .exr or .hdr)";
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != size_t(image.width) * size_t(image.height) * 3)
    return path + ": internal error: image of " + std::to_string(image.width) + "x" + std::to_string(image.height) +
           " has " + std::to_string(image.pixels.size()) + " values";

  // Nothing non-finite reaches a file: the model is finite on every style the loader accepts
  // (tests/test_property.cpp), so a NaN or Inf here is a bug, refused instead of written as black.
  ImageWriteReport local;
  ImageWriteReport& rep = report ? *report : local;
  rep = ImageWriteReport{};
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    if (std::isfinite(image.pixels[i])) continue;
    if (rep.nonFinite++ == 0) rep.firstNonFinite = i / 3;
  }
  if (rep.nonFinite > 0) {
    const std::size_t x = rep.firstNonFinite % std::size_t(image.width), y = rep.firstNonFinite / std::size_t(image.width);
    return path + ": internal error: " + std::to_string(rep.nonFinite) + " values are not finite (the first at pixel " +
           std::to_string(x) + ", " + std::to_string(y) + "); nothing written (a bug: please report it with the style)";
  }
  // Negative values (rounding below zero) become 0; half stays in range.
  const bool half = ext == ".exr" && options.exrHalf;
  const float limit = half ? 65504.0f : 3.0e38f;
  for (float& v : image.pixels) {
    if (v < 0.0f) {
      v = 0.0f;
    } else if (v > limit) {
      ++rep.clampedToHalf;
      v = limit;
    }
  }

  const bool ldr = ext == ".png";
  const OIIO::TypeDesc fileType = ldr ? (options.png16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8)
                                      : (half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
  OIIO::ImageSpec spec(image.width, image.height, 3, fileType);
  if (ext == ".exr") spec.attribute("compression", "zip");
  if (!options.styleJson.empty()) {
    spec.attribute("aoas:style", options.styleJson);
    spec.attribute("ImageDescription", options.styleJson);
  }
  for (const auto& [key, value] : options.attributes) spec.attribute(key, value);
  spec.attribute("Software", "AOAS Sky Studio");
  // The date (imageDateTime): left empty unless SOURCE_DATE_EPOCH names one, so that the same
  // style and options give the same bytes (OpenImageIO writes the current time where DateTime
  // is not set at all).
  std::string dateError;
  const std::string date = imageDateTime(&dateError);
  if (!dateError.empty()) return path + ": " + dateError + "; nothing written";
  spec.attribute("DateTime", date);
  if (ldr) spec.attribute("oiio:ColorSpace", "sRGB");
  else spec.attribute("oiio:ColorSpace", "linear");

  // Encoded into memory (OpenImageIO's writer picks the format from the name's extension); the
  // bytes reach the disk through the one staged write (sky_core/staged_write.h).
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return path + ": cannot create an image writer: " + OIIO::geterror();
  bytes.clear();
  OIIO::Filesystem::IOVecOutput memory(bytes);
  if (!out->set_ioproxy(&memory)) return path + ": internal error: the " + ext + " writer cannot write to memory";
  auto abandon = [&](const std::string& why) {
    out->close();
    return path + ": cannot encode: " + why;
  };
  if (!out->open(path, spec)) return path + ": cannot encode: " + out->geterror();
  const int op = toneOperatorId(options.tonemap.op);
  const float exposure = float(options.tonemap.exposure);
  const float scale = options.png16 ? 65535.0f : 255.0f;
  std::vector<float> chunk;
  for (int y0 = 0; y0 < image.height; y0 += kRowsPerChunk) {
    const int y1 = std::min(image.height, y0 + kRowsPerChunk);
    const float* rows = &image.pixels[size_t(y0) * image.width * 3];
    if (ldr) {
      // Tone map, encode, dither, then hand OpenImageIO values already on the integer grid.
      chunk.resize(size_t(y1 - y0) * image.width * 3);
      for (int y = y0; y < y1; ++y) {
        for (int x = 0; x < image.width; ++x) {
          const size_t i = (size_t(y) * image.width + x) * 3, j = (size_t(y - y0) * image.width + x) * 3;
          const glm::vec3 c = gpu::tonemapToSrgb(
              glm::vec3(image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]), exposure, op);
          for (int k = 0; k < 3; ++k) {
            const float q = std::round(c[k] * scale + ditherNoise(uint32_t(x), uint32_t(y), uint32_t(k)));
            chunk[j + k] = std::clamp(q, 0.0f, scale) / scale;
          }
        }
      }
      rows = chunk.data();
    }
    if (!out->write_scanlines(y0, y1, 0, OIIO::TypeDesc::FLOAT, rows)) return abandon(out->geterror());
  }
  if (!out->close()) return path + ": cannot encode: " + out->geterror();
  return {};
}

std::string writeImage(const std::string& path, RgbImage& image, const ImageWriteOptions& options,
                       ImageWriteReport* report) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return path + ": output folder \"" + dir.string() + "\" does not exist";
  std::vector<unsigned char> bytes;
  if (std::string error = encodeImage(path, image, options, bytes, report); !error.empty()) return error;
  const std::string reason = writeFileStaged(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return reason.empty() ? "" : path + ": cannot write: " + reason;
}

std::string readImage(const std::string& path, RgbImage& image, std::string* styleJson) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return path + ": cannot read: " + OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  image.width = spec.width;
  image.height = spec.height;
  image.pixels.assign(size_t(spec.width) * spec.height * 3, 0.0f);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, image.pixels.data())) return path + ": " + in->geterror();
  if (styleJson) *styleJson = spec.get_string_attribute("aoas:style", spec.get_string_attribute("ImageDescription"));
  in->close();
  return {};
}

}  // namespace sky

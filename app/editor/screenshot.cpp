#include "editor/screenshot.h"

#include <epoxy/gl.h>

#include <cstring>
#include <memory>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "sky_core/staged_write.h"

namespace sky::editor {

std::string saveScreenshot(const std::string& path, int width, int height) {
  if (width < 1 || height < 1) return "screenshot " + path + ": the window has no size";
  std::vector<unsigned char> rgb(size_t(width) * size_t(height) * 3);
  GLint previousReadFramebuffer = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previousReadFramebuffer);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(previousReadFramebuffer));
  // GL's first row is the bottom one; a PNG's is the top.
  const size_t rowBytes = size_t(width) * 3;
  std::vector<unsigned char> row(rowBytes);
  for (int y = 0; y < height / 2; ++y) {
    unsigned char* top = &rgb[size_t(y) * rowBytes];
    unsigned char* bottom = &rgb[size_t(height - 1 - y) * rowBytes];
    std::memcpy(row.data(), top, rowBytes);
    std::memcpy(top, bottom, rowBytes);
    std::memcpy(bottom, row.data(), rowBytes);
  }
  // Encoded in memory, written through the staged write (sky_core/staged_write.h).
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(path);
  if (!out) return "screenshot " + path + ": " + OIIO::geterror();
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput memory(bytes);
  if (!out->set_ioproxy(&memory)) return "screenshot " + path + ": this image format cannot be written to memory";
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  spec.attribute("Software", "AOAS Sky Studio editor");
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data()) || !out->close())
    return "screenshot " + path + ": " + out->geterror();
  const std::string reason = writeFileStaged(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return reason.empty() ? "" : "screenshot " + path + ": cannot write: " + reason;
}

}  // namespace sky::editor

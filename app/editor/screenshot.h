// A screenshot of the editor window: the default framebuffer as drawn this frame, read back
// with glReadPixels and written as an 8-bit sRGB PNG (the pixels are display values already;
// sky::writeImage would tone-map them as if they were radiance).
#pragma once

#include <string>

namespace sky::editor {

// Reads the current context's back buffer (width x height pixels) and writes it to path.
// "" on success, else the reason.
std::string saveScreenshot(const std::string& path, int width, int height);

}  // namespace sky::editor

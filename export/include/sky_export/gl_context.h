// A headless OpenGL 4.5 (or 3.3) core context through EGL, for rendering into FBOs with
// no window: EGL_PLATFORM_SURFACELESS_MESA first (Mesa, llvmpipe), then
// EGL_EXT_platform_device (NVIDIA and other vendor drivers). libepoxy loads GL and EGL.
#pragma once

#include <memory>
#include <string>

namespace sky {

class HeadlessGlContext {
 public:
  // Returns nullptr and sets *error (one line, says which step failed) when no context
  // can be made.
  static std::unique_ptr<HeadlessGlContext> create(std::string* error);
  ~HeadlessGlContext();
  HeadlessGlContext(const HeadlessGlContext&) = delete;
  HeadlessGlContext& operator=(const HeadlessGlContext&) = delete;

  bool makeCurrent();
  // "Mesa llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 core, EGL surfaceless"
  const std::string& description() const { return description_; }

 private:
  HeadlessGlContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string description_;
};

// An RGBA8 texture behind a framebuffer, bound at construction: what the editor's preview draws
// into (the bench and the tests draw into one the same way). Needs a current context.
class Rgba8Canvas {
 public:
  Rgba8Canvas(int width, int height);
  ~Rgba8Canvas();
  Rgba8Canvas(const Rgba8Canvas&) = delete;
  Rgba8Canvas& operator=(const Rgba8Canvas&) = delete;
  void bind() const;

 private:
  unsigned texture_ = 0, fbo_ = 0;
};

}  // namespace sky

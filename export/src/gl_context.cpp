#include "sky_export/gl_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <map>
#include <mutex>
#include <vector>

namespace sky {
namespace {

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// Tries to make a core-profile context of the given version on an initialised display.
EGLContext createCoreContext(EGLDisplay display, EGLConfig config, int major, int minor) {
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, major, EGL_CONTEXT_MINOR_VERSION, minor,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  return eglCreateContext(display, config, EGL_NO_CONTEXT, attribs);
}

// EGL hands every caller the same display for the same platform, and eglTerminate ends
// every context on it: the display is terminated only when its last context goes, so that
// one renderer's end does not break another that is still alive.
std::mutex gDisplayMutex;
std::map<EGLDisplay, int> gDisplayUsers;

void retainDisplay(EGLDisplay display) {
  std::lock_guard<std::mutex> lock(gDisplayMutex);
  ++gDisplayUsers[display];
}

// Releases one context's hold (retained = true) or a failed create's (false).
void releaseDisplay(EGLDisplay display, bool retained) {
  std::lock_guard<std::mutex> lock(gDisplayMutex);
  auto it = gDisplayUsers.find(display);
  if (it != gDisplayUsers.end()) {
    if (retained) --it->second;
    if (it->second > 0) return;  // other contexts still live on it
    gDisplayUsers.erase(it);
  }
  eglTerminate(display);
}

}  // namespace

std::unique_ptr<HeadlessGlContext> HeadlessGlContext::create(std::string* error) {
  auto fail = [&](const std::string& why) -> std::unique_ptr<HeadlessGlContext> {
    if (error) *error = why;
    return nullptr;
  };
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!clientExtensions) return fail("EGL: no client extensions (is libEGL installed?)");

  EGLDisplay display = EGL_NO_DISPLAY;
  std::string platform;
  if (hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
    display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY && !eglInitialize(display, nullptr, nullptr)) display = EGL_NO_DISPLAY;
    platform = "EGL surfaceless";
  }
  if (display == EGL_NO_DISPLAY && hasExtension(clientExtensions, "EGL_EXT_platform_device")) {
    EGLint count = 0;
    eglQueryDevicesEXT(0, nullptr, &count);
    std::vector<EGLDeviceEXT> devices(size_t(count > 0 ? count : 0));
    if (count > 0 && eglQueryDevicesEXT(count, devices.data(), &count)) {
      for (EGLDeviceEXT device : devices) {
        display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
        if (display != EGL_NO_DISPLAY && eglInitialize(display, nullptr, nullptr)) break;
        display = EGL_NO_DISPLAY;
      }
    }
    platform = "EGL device";
  }
  if (display == EGL_NO_DISPLAY)
    return fail("EGL: neither EGL_MESA_platform_surfaceless nor EGL_EXT_platform_device gave a display");

  if (!eglBindAPI(EGL_OPENGL_API)) return fail("EGL: the display has no desktop OpenGL API");
  // We render into FBOs only; a pbuffer-capable config is what surfaceless displays offer
  // (eglChooseConfig would otherwise ask for window surfaces). Without one, a context with
  // no config at all (EGL_KHR_no_config_context) does as well.
  const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = EGL_NO_CONFIG_KHR;
  EGLint configs = 0;
  if (!eglChooseConfig(display, configAttribs, &config, 1, &configs) || configs < 1) {
    config = EGL_NO_CONFIG_KHR;
    if (!hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
      releaseDisplay(display, false);
      return fail("EGL: no OpenGL-renderable config");
    }
  }
  EGLContext context = createCoreContext(display, config, 4, 5);
  if (context == EGL_NO_CONTEXT) context = createCoreContext(display, config, 3, 3);
  if (context == EGL_NO_CONTEXT) {
    releaseDisplay(display, false);
    return fail("EGL: could not create an OpenGL 3.3+ core context");
  }
  retainDisplay(display);
  std::unique_ptr<HeadlessGlContext> ctx(new HeadlessGlContext());
  ctx->display_ = display;
  ctx->context_ = context;
  if (!ctx->makeCurrent()) return fail("EGL: eglMakeCurrent without a surface failed (EGL_KHR_surfaceless_context?)");
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  ctx->description_ = std::string(renderer ? renderer : "?") + ", OpenGL " + (version ? version : "?") + ", " + platform;
  return ctx;
}

HeadlessGlContext::~HeadlessGlContext() {
  EGLDisplay display = static_cast<EGLDisplay>(display_);
  if (display != EGL_NO_DISPLAY) {
    // Release this thread's current context only if it is ours (another may be in use).
    if (eglGetCurrentContext() == static_cast<EGLContext>(context_))
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display, static_cast<EGLContext>(context_));
    releaseDisplay(display, context_ != nullptr);
  }
}

bool HeadlessGlContext::makeCurrent() {
  return eglMakeCurrent(static_cast<EGLDisplay>(display_), EGL_NO_SURFACE, EGL_NO_SURFACE,
                        static_cast<EGLContext>(context_)) == EGL_TRUE;
}

Rgba8Canvas::Rgba8Canvas(int width, int height) {
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glGenFramebuffers(1, &fbo_);
  bind();
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
}

Rgba8Canvas::~Rgba8Canvas() {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo_);
  glDeleteTextures(1, &texture_);
}

void Rgba8Canvas::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, fbo_); }

}  // namespace sky

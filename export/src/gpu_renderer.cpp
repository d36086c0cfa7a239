// The GPU backend: the shared model as a fragment shader over a full-screen triangle,
// rendered in tiles into an RGBA32F framebuffer and read back.
#include <epoxy/gl.h>

#include <algorithm>
#include <cstring>

#include "sky_core/evaluator.h"
#include "sky_export/gl_context.h"
#include "sky_export/renderer.h"
#include "sky_export/shader_assembly.h"

namespace sky {
namespace {

// Tiles keep each draw short (GPU watchdogs, llvmpipe latency) and give progress.
constexpr int kTileSize = 512;

GLuint compileShader(GLenum type, const std::string& source, std::string* error) {
  GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(size_t(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    *error = std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log;
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

class GpuSkyRenderer final : public SkyRenderer {
 public:
  static std::unique_ptr<GpuSkyRenderer> create(const Style& style, std::optional<ModelTier> tier, std::string* error) {
    std::unique_ptr<HeadlessGlContext> context = HeadlessGlContext::create(error);
    if (!context) return nullptr;
    std::unique_ptr<GpuSkyRenderer> r(new GpuSkyRenderer(style, tier, std::move(context)));
    if (!r->build(error)) return nullptr;
    return r;
  }

  ~GpuSkyRenderer() override {
    context_->makeCurrent();
    if (program_) glDeleteProgram(program_);
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (texture_) glDeleteTextures(1, &texture_);
    if (vao_) glDeleteVertexArrays(1, &vao_);
  }

  Backend backend() const override { return Backend::Gpu; }
  std::string description() const override {
    return "GPU (" + std::string(toString(sky_.tier())) + "): " + context_->description();
  }
  int maxImageSize() const override { return maxSize_; }

  RgbImage renderView(const ViewBasis& b, int width, int height, const ProgressFn& progress) override {
    glUseProgram(program_);
    glUniform1i(uniform("uProjection"), 0);
    glUniform3f(uniform("uForward"), float(b.forward.x), float(b.forward.y), float(b.forward.z));
    glUniform3f(uniform("uRight"), float(b.right.x), float(b.right.y), float(b.right.z));
    glUniform3f(uniform("uDown"), float(b.down.x), float(b.down.y), float(b.down.z));
    return render(width, height, progress);
  }

  RgbImage renderEquirect(int width, int height, double yawRadians, const ProgressFn& progress) override {
    glUseProgram(program_);
    glUniform1i(uniform("uProjection"), 1);
    glUniform1f(uniform("uYaw"), float(yawRadians));
    return render(width, height, progress);
  }

 private:
  GpuSkyRenderer(const Style& style, std::optional<ModelTier> tier, std::unique_ptr<HeadlessGlContext> context)
      : sky_(style, tier), features_(shaderFeaturesFor(style, sky_.tier())), context_(std::move(context)) {}

  GLint uniform(const char* name) const { return glGetUniformLocation(program_, name); }

  bool build(std::string* error) {
    if (sky_.tier() == ModelTier::Reference) {
      *error = "the reference tier runs on the CPU only";
      return false;
    }
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    const int glsl = (major > 4 || (major == 4 && minor >= 5)) ? 450 : 330;
    GLuint vs = compileShader(GL_VERTEX_SHADER, skyVertexShader(glsl), error);
    if (!vs) return false;
    GLuint fs = compileShader(GL_FRAGMENT_SHADER, assembleSkyFragmentShader(features_, glsl), error);
    if (!fs) {
      glDeleteShader(vs);
      return false;
    }
    program_ = glCreateProgram();
    glAttachShader(program_, vs);
    glAttachShader(program_, fs);
    glLinkProgram(program_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = GL_FALSE;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      glGetProgramInfoLog(program_, sizeof log, nullptr, log);
      *error = std::string("shader link: ") + log;
      return false;
    }
    GLint maxTexture = 0, maxViewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
    maxSize_ = std::min({maxTexture, maxViewport[0], maxViewport[1]});
    glGenVertexArrays(1, &vao_);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, kTileSize, kTileSize, 0, GL_RGBA, GL_FLOAT, nullptr);
    glGenFramebuffers(1, &fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      *error = "an RGBA32F framebuffer is not supported";
      return false;
    }
    uploadSkyParams();
    return glGetError() == GL_NO_ERROR || (*error = "OpenGL error while setting up the renderer", false);
  }

  void uploadSkyParams() {
    const gpu::SkyParams& p = sky_.floatParams();
    glUseProgram(program_);
    auto i1 = [&](const char* n, int v) { glUniform1i(uniform(n), v); };
    auto f1 = [&](const char* n, float v) { glUniform1f(uniform(n), v); };
    auto f3 = [&](const char* n, const glm::vec3& v) { glUniform3f(uniform(n), v.x, v.y, v.z); };
    i1("uSky.model", p.model);
    i1("uSky.viewSamples", p.viewSamples);
    i1("uSky.lightSamples", p.lightSamples);
    i1("uSky.groundMode", p.groundMode);
    f1("uSky.planetRadius", p.planetRadius);
    f1("uSky.atmosphereHeight", p.atmosphereHeight);
    f1("uSky.rayleighScaleHeight", p.rayleighScaleHeight);
    f1("uSky.mieScaleHeight", p.mieScaleHeight);
    f1("uSky.ozoneCenter", p.ozoneCenter);
    f1("uSky.ozoneHalfWidth", p.ozoneHalfWidth);
    f1("uSky.viewerAltitude", p.viewerAltitude);
    f1("uSky.mieG", p.mieG);
    f3("uSky.rayleighScattering", p.rayleighScattering);
    f3("uSky.mieScattering", p.mieScattering);
    f3("uSky.mieExtinction", p.mieExtinction);
    f3("uSky.ozoneAbsorption", p.ozoneAbsorption);
    f3("uSky.oneilRayleigh", p.oneilRayleigh);
    f3("uSky.oneilMieScattering", p.oneilMieScattering);
    f3("uSky.oneilExtinction", p.oneilExtinction);
    f3("uSky.sunIlluminance", p.sunIlluminance);
    f3("uSky.sunDirection", p.sunDirection);
    f1("uSky.sunAngularRadius", p.sunAngularRadius);
    f1("uSky.sunLimbDarkening", p.sunLimbDarkening);
    f3("uSky.sunDiskRadiance", p.sunDiskRadiance);
    f3("uSky.groundColor", p.groundColor);
    f3("uSky.groundAmbient", p.groundAmbient);
    f3("uUp", glm::vec3(0.0f, 1.0f, 0.0f));
  }

  RgbImage render(int width, int height, const ProgressFn& progress) {
    RgbImage image{width, height, std::vector<float>(size_t(width) * size_t(height) * 3)};
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glBindVertexArray(vao_);
    glUniform2f(uniform("uImageSize"), float(width), float(height));
    std::vector<float> tile(size_t(kTileSize) * kTileSize * 4);
    const int tilesX = (width + kTileSize - 1) / kTileSize, tilesY = (height + kTileSize - 1) / kTileSize;
    int done = 0;
    for (int ty = 0; ty < tilesY; ++ty) {
      for (int tx = 0; tx < tilesX; ++tx) {
        // GL pixel rows count from the bottom: tile (tx, ty) covers GL rows [y0, y0 + h).
        const int x0 = tx * kTileSize, y0 = ty * kTileSize;
        const int w = std::min(kTileSize, width - x0), h = std::min(kTileSize, height - y0);
        glViewport(0, 0, w, h);
        glUniform2f(uniform("uTileOffset"), float(x0), float(y0));
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, tile.data());
        for (int j = 0; j < h; ++j) {
          const int imageRow = height - 1 - (y0 + j);
          float* dst = &image.pixels[(size_t(imageRow) * width + x0) * 3];
          const float* src = &tile[size_t(j) * w * 4];
          for (int i = 0; i < w; ++i) std::memcpy(dst + 3 * i, src + 4 * i, 3 * sizeof(float));
        }
        if (progress) progress(double(++done) / (tilesX * tilesY));
      }
    }
    return image;
  }

  SkyEvaluator sky_;  // the parameters (and the ground ambient) exactly as the CPU has them
  ShaderFeatures features_;
  std::unique_ptr<HeadlessGlContext> context_;
  GLuint program_ = 0, vao_ = 0, texture_ = 0, fbo_ = 0;
  int maxSize_ = 0;
};

}  // namespace

std::unique_ptr<SkyRenderer> makeGpuRenderer(const Style& style, std::optional<ModelTier> tier, std::string* error) {
  std::string local;
  return GpuSkyRenderer::create(style, tier, error ? error : &local);
}

}  // namespace sky

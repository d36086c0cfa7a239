#include "sky_export/gpu_renderer.h"

#include <epoxy/gl.h>

#include "sky_core/auto_tier.h"
#include "sky_core/sky_params.h"

#include <algorithm>
#include <initializer_list>
#include <optional>
#include <cstring>
#include <type_traits>

#include "aoas_sky_params_fields.h"

namespace sky {
namespace {

// Tiles keep each offscreen draw short (GPU watchdogs, llvmpipe latency) and give progress.
constexpr int kTileSize = 512;
// The texture unit the transmittance table is bound to: not 0, which a host's own drawing
// (the editor's ImGui) rebinds between our draws.
constexpr int kTableUnit = 5;
// The view table's four planes (Rayleigh sums, Mie sums, transmittance, multiple scattering),
// on units 6 to 9; the multiple-scattering table on unit 10.
constexpr int kViewUnit = 6;
constexpr int kViewPlanes = 4;
constexpr const char* kViewSamplers[kViewPlanes] = {"uViewRayleigh", "uViewMie", "uViewTransmittance", "uViewMultiple"};
// The multiple-scattering table's planes (psi_ms, then its moments: lut.h) on units 10, 11, 14
// and 15, and the first pass's second order, which its second pass reads, on unit 4.
constexpr int kMsPlaneCount = gpu::kMsPlanes;
constexpr int kMsUnits[kMsPlaneCount] = {10, 11, 14, 15};
constexpr const char* kMsSamplers[kMsPlaneCount] = {"uMultipleScattering", "uMultipleScatteringAnisotropic",
                                                     "uMultipleScatteringSpread", "uMultipleScatteringSunward"};
constexpr int kMsOrderUnit = 4;
static_assert(kMsPlaneCount == 4, "the first bake pass writes the second order and three moments: four targets");
// The baked cloud noise's atlas (clouds.noise "baked") on unit 3.
constexpr int kCloudNoiseUnit = 3;
// The layer's shadow map (atmosphere.cloudShadows) on unit 1.
constexpr int kCloudShadowMapUnit = 1;
// The cloud panorama (setCloudPanoramaWidth) on unit 2.
constexpr int kCloudPanoramaUnit = 2;
// Previews: the preview table's two planes (sky_model.glsl, previewTableTexel) on units 12, 13.
constexpr int kPreviewUnit = 12;
constexpr const char* kPreviewSamplers[2] = {"uPreviewLight", "uPreviewMie"};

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

// Compiles and links a full-screen-triangle program around a fragment shader.
GLuint linkProgram(int glslVersion, const std::string& fragment, std::string* error) {
  GLuint vs = compileShader(GL_VERTEX_SHADER, skyVertexShader(glslVersion), error);
  if (!vs) return 0;
  GLuint fs = compileShader(GL_FRAGMENT_SHADER, fragment, error);
  if (!fs) {
    glDeleteShader(vs);
    return 0;
  }
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    *error = std::string("shader link: ") + log;
    glDeleteProgram(program);
    return 0;
  }
  return program;
}

// A w x h RGBA32F texture on `unit`, clamped at the edges, with one level and `filter`.
void allocateTableTexture(GLuint texture, int unit, int w, int h, GLint filter) {
  glActiveTexture(GLenum(GL_TEXTURE0 + unit));
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glActiveTexture(GL_TEXTURE0);
}

// Binds each texture to its unit (2-D), leaving the active unit as it was.
void bindOnUnits(std::initializer_list<std::pair<int, GLuint>> bindings) {
  GLint active = GL_TEXTURE0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (const auto& [unit, texture] : bindings) {
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
    glBindTexture(GL_TEXTURE_2D, texture);
  }
  glActiveTexture(GLenum(active));
}

// Draws the current program's full-screen triangle into `count` textures (w x h; output i
// into textures[i]) through `fbo`, restoring the caller's framebuffer and viewport; false when
// the target is incomplete.
bool drawIntoTextures(GLuint fbo, const GLuint* textures, int count, GLuint vao, int w, int h) {
  GLint previous = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  GLint viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_VIEWPORT, viewport);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  GLenum buffers[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
  for (int i = 0; i < count; ++i)
    glFramebufferTexture2D(GL_FRAMEBUFFER, buffers[i], GL_TEXTURE_2D, textures[i], 0);
  glDrawBuffers(count, buffers);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  if (complete) {
    glViewport(0, 0, w, h);
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  return complete;
}

}  // namespace

std::unique_ptr<GpuSkyRenderer> GpuSkyRenderer::createHeadless(const Style& style, std::optional<ModelTier> tier,
                                                               std::string* error) {
  std::string local;
  if (!error) error = &local;
  std::unique_ptr<HeadlessGlContext> context = HeadlessGlContext::create(error);
  if (!context) return nullptr;
  std::unique_ptr<GpuSkyRenderer> r(new GpuSkyRenderer());
  r->contextDescription_ = context->description();
  r->ownedContext_ = std::move(context);
  if (!r->initialise(style, tier, error)) return nullptr;
  return r;
}

std::unique_ptr<GpuSkyRenderer> GpuSkyRenderer::createInCurrentContext(const Style& style,
                                                                       std::optional<ModelTier> tier,
                                                                       std::string* error) {
  std::string local;
  if (!error) error = &local;
  std::unique_ptr<GpuSkyRenderer> r(new GpuSkyRenderer());
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  r->contextDescription_ = std::string(renderer ? renderer : "?") + ", OpenGL " + (version ? version : "?");
  if (!r->initialise(style, tier, error)) return nullptr;
  return r;
}

GpuSkyRenderer::~GpuSkyRenderer() {
  if (ownedContext_) ownedContext_->makeCurrent();
  for (const SkyPass& pass : passes_) glDeleteProgram(pass.program);
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (stencil_) glDeleteRenderbuffers(1, &stencil_);
  if (texture_) glDeleteTextures(1, &texture_);
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (patternUbo_) glDeleteBuffers(1, &patternUbo_);
  if (cloudNoiseTexture_) glDeleteTextures(1, &cloudNoiseTexture_);
  if (cloudShadowTexture_) glDeleteTextures(1, &cloudShadowTexture_);
  if (panoramaTexture_) glDeleteTextures(1, &panoramaTexture_);
  if (panoramaFbo_) glDeleteFramebuffers(1, &panoramaFbo_);
  if (bakeProgram_) glDeleteProgram(bakeProgram_);
  if (tableFbo_) glDeleteFramebuffers(1, &tableFbo_);
  if (tableTexture_) glDeleteTextures(1, &tableTexture_);
  if (viewProgram_) glDeleteProgram(viewProgram_);
  if (viewFbo_) glDeleteFramebuffers(1, &viewFbo_);
  if (viewTextures_[0]) glDeleteTextures(kViewPlanes, viewTextures_);
  if (msProgram_) glDeleteProgram(msProgram_);
  if (msOrderProgram_) glDeleteProgram(msOrderProgram_);
  if (msFbo_) glDeleteFramebuffers(1, &msFbo_);
  if (msTextures_[0]) glDeleteTextures(kMsPlaneCount, msTextures_);
  if (msSecondTexture_) glDeleteTextures(1, &msSecondTexture_);
  if (previewProgram_) glDeleteProgram(previewProgram_);
  if (previewFbo_) glDeleteFramebuffers(1, &previewFbo_);
  if (previewTextures_[0]) glDeleteTextures(2, previewTextures_);
}

std::string GpuSkyRenderer::description() const {
  return "GPU (" + std::string(toString(sky_->tier())) + (features_.viewTable ? ", view table " + std::to_string(viewWidth_) + "x" + std::to_string(viewHeight_) : std::string()) +
         "): " + contextDescription_;
}

int GpuSkyRenderer::uniform(const char* name) const { return glGetUniformLocation(active_, name); }
int GpuSkyRenderer::uniformOf(unsigned program, const char* name) const { return glGetUniformLocation(program, name); }

bool GpuSkyRenderer::initialise(const Style& style, std::optional<ModelTier> tier, std::string* error) {
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major < 3 || (major == 3 && minor < 3)) {
    *error = "OpenGL " + std::to_string(major) + "." + std::to_string(minor) + " is too old (3.3 core needed)";
    return false;
  }
  glslVersion_ = (major > 4 || (major == 4 && minor >= 5)) ? 450 : 330;
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string rendererName = renderer ? renderer : "";
  softwareRasteriser_ = rendererName.find("llvmpipe") != std::string::npos ||
                        rendererName.find("softpipe") != std::string::npos ||
                        rendererName.find("SwiftShader") != std::string::npos;
  GLint maxTexture = 0, maxViewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
  maxSize_ = std::min({maxTexture, maxViewport[0], maxViewport[1]});
  glGenVertexArrays(1, &vao_);
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, kTileSize, kTileSize, 0, GL_RGBA, GL_FLOAT, nullptr);
  GLint previous = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  // A stencil for the lut tier's two-pass tiles (renderOffscreen).
  glGenRenderbuffers(1, &stencil_);
  glBindRenderbuffer(GL_RENDERBUFFER, stencil_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, kTileSize, kTileSize);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, stencil_);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
  if (!complete) {
    *error = "an RGBA32F framebuffer with a depth-stencil attachment is not supported";
    return false;
  }
  return setStyle(style, tier, error);
}

bool GpuSkyRenderer::setStyle(const Style& style, std::optional<ModelTier> tier, std::string* error) {
  // Every GL call below goes to this renderer's context (several headless renderers may live
  // in one process: each call made current before, not only the draws).
  if (ownedContext_) ownedContext_->makeCurrent();
  std::string local;
  if (!error) error = &local;
  // No CPU tables for the lut tier (they live on the GPU), but those multiple scattering's ground
  // ambient reads, shared with the evaluator before this edit where their inputs are unchanged.
  auto next = std::make_unique<SkyEvaluator>(resolveAutoStyle(style, tier),
                                             EvaluatorOptions{.tier = std::nullopt, .previous = sky_.get(), .cpuTables = false});
  if (next->tier() == ModelTier::Reference) {
    *error = "the reference tier runs on the CPU only";
    return false;
  }
  ShaderFeatures features = shaderFeaturesFor(style, next->tier());
  if (keep_ & kKeepMieAndOzone) features.mie = features.ozone = true;
  if (keep_ & kKeepShadowTest) features.planetShadow = true;
  if (keep_ & kKeepGroundModes) features.groundMode = -1;
  // Not under a pattern layer: llvmpipe's compiler takes minutes over a shader that inlines
  // both the table read and the integration at each of the pattern's sky reads (measured: 277 s
  // cold for ambiguity.json); patterned lut skies integrate every pixel, on the CPU too. Except
  // a preview of a cloud layer with a panorama: its passes that march the layer integrate, and
  // once the panorama is complete the views are the clear sky's preview under the panorama.
  const bool panoramaPreview =
      viewTableOnly_ && panoramaAskedWidth_ > 0 && features.cloudLayer && !features.ambiguity;
  features.viewTable = viewTableWidth_ > 0 && viewTableHeight_ > 0 && features.tier == gpu::kModelLut &&
                       !features.ambiguity && (!features.clouds || panoramaPreview);
  features.viewTableOnly = features.viewTable && viewTableOnly_;
  features.preview = viewTableOnly_;
  features.previewMieInTable = features.viewTableOnly && features.mie &&
                               previewTableCarriesMiePhase(style.scattering.mieAnisotropy, viewTableWidth_, viewTableHeight_);
  const bool rebuild = passes_.empty() || !(features == features_);
  // What the tables were baked from, before this edit (an edit that touches none of their
  // inputs keeps them: sameTransmittanceInputs, sameViewTableInputs).
  const bool hadTables = sky_ && !rebuild && tableTexture_ && !tableSourceChanged_;
  tableSourceChanged_ = false;
  const gpu::SkyParams before = sky_ ? sky_->floatParams() : gpu::SkyParams{};
  sky_ = std::move(next);
  features_ = features;
  tonemap_ = style.tonemap;
  if (rebuild) {  // the bakes are compiled for the features too
    if (viewProgram_) glDeleteProgram(viewProgram_);
    if (msProgram_) glDeleteProgram(msProgram_);
    if (msOrderProgram_) glDeleteProgram(msOrderProgram_);
    msOrderProgram_ = 0;
    if (previewProgram_) glDeleteProgram(previewProgram_);
    viewProgram_ = msProgram_ = previewProgram_ = 0;
  }
  if (rebuild) {
    for (const SkyPass& pass : passes_) glDeleteProgram(pass.program);
    passes_.clear();
    active_ = 0;
  }
  const gpu::SkyParams& now = sky_->floatParams();
  // Upload the evaluator's tables (setTableSource): it has both for a style with multiple
  // scattering, whichever the tier.
  const bool fromCpu = features_.multipleScattering && sky_->transmittanceTable() && sky_->multipleScatteringTable() &&
                       sky_->multipleScatteringTable()->width == kMsPlaneCount * kMsTableWidth &&
                       sky_->multipleScatteringTable()->height == kMsTableHeight &&
                       (tableSource_ == TableSource::Cpu || (tableSource_ == TableSource::Auto && softwareRasteriser_));
  const bool sameSource = fromCpu == tablesFromCpu_;
  tablesFromCpu_ = fromCpu;
  const bool keepTransmittance = hadTables && sameSource && sameTransmittanceInputs(before, now);
  const bool keepView = keepTransmittance && viewTextures_[0] && viewBakedWidth_ == viewTableWidth_ &&
                        viewBakedHeight_ == viewTableHeight_ && sameViewTableInputs(before, now);
  const bool keepMultiple = keepTransmittance && msTextures_[0] && sameMultipleScatteringInputs(before, now);
  const bool tables = features_.tier == gpu::kModelLut || features_.multipleScattering;
  if (fromCpu) {
    if (!keepTransmittance) uploadTransmittance(*sky_->transmittanceTable());
    if (!keepMultiple) uploadMultipleScattering(*sky_->multipleScatteringTable());
  } else {
    if (tables && !keepTransmittance && !bakeTransmittance(error)) return false;
    if (features_.multipleScattering && !keepMultiple && !bakeMultipleScattering(error)) return false;
  }
  if (features_.viewTable && !keepView && !bakeViewTable(error)) return false;
  if (features_.cloudNoise) uploadCloudNoise();
  if (features_.cloudAirShadow) uploadCloudShadowMap();
  // The panorama holds the layer of the parameters it was filled from: kept only when this edit
  // changed none of them (an exposure, a tonemap), else emptied.
  {
    const gpu::PatternParams* pattern = sky_->floatPattern();
    const bool samePanorama = !rebuild && pattern && panoramaPattern_ &&
                              std::memcmp(&before, &now, sizeof(gpu::SkyParams)) == 0 &&
                              std::memcmp(pattern, panoramaPattern_.get(), sizeof(gpu::PatternParams)) == 0;
    if (!samePanorama) panoramaRows_ = 0;
    if (pattern) panoramaPattern_ = std::make_unique<gpu::PatternParams>(*pattern);
    else panoramaPattern_.reset();
    setCloudPanoramaWidth(panoramaAskedWidth_, panoramaReadWhileFilling_);
  }
  // A preview's table holds the ground, the phase and the sun's illuminance too: re-made at
  // every edit from the view table (one pass over its texels, ~1 ms on llvmpipe).
  if (features_.viewTableOnly && !bakePreviewTable(error)) return false;
  ++paramsVersion_;  // each pass takes the new parameters when next used (after the bakes: they
                     // carry the view table's size)
  // A renderer that draws into its host's window builds its preview's pass now, so that a
  // shader that fails to build fails here; headless ones build each pass when first used (an
  // equirect export never needs the square-view pass, and llvmpipe takes seconds per build).
  if (!ownedContext_ &&
      !useSkyPass({int(GpuProjection::View), true, toneOperatorId(tonemap_.op), cloudViewTableRead(), true, true,
                   cloudPanoramaMode()},
                  error))
    return false;
  if (glGetError() != GL_NO_ERROR) {
    *error = "OpenGL error while setting the style";
    return false;
  }
  return true;
}

unsigned GpuSkyRenderer::useSkyPass(const SkyPassVariant& variant, std::string* error) {
  std::string local;
  if (!error) error = &local;
  auto pass = std::find_if(passes_.begin(), passes_.end(), [&](const SkyPass& p) { return p.variant == variant; });
  if (pass == passes_.end()) {
    const GLuint program = linkProgram(glslVersion_, assembleSkyFragmentShader(features_, variant, glslVersion_), error);
    if (!program) {
      lastError_ = "the GPU sky shader does not build: " + *error;
      return 0;
    }
    passes_.push_back({variant, program, 0});
    pass = passes_.end() - 1;
  }
  active_ = pass->program;
  if (pass->paramsVersion != paramsVersion_) {
    uploadSkyParams(pass->program);
    pass->paramsVersion = paramsVersion_;
  }
  glUseProgram(pass->program);
  return pass->program;
}

// The transmittance table, baked on the GPU into a float texture by the model's own texel
// function, then bound for the sky pass to fetch.
bool GpuSkyRenderer::bakeTransmittance(std::string* error) {
  if (!bakeProgram_) {
    bakeProgram_ = linkProgram(glslVersion_, assembleTransmittanceBakeShader(glslVersion_), error);
    if (!bakeProgram_) return false;
  }
  const gpu::SkyParams& p = sky_->floatParams();
  ensureTransmittanceTexture(p.transmittanceWidth, p.transmittanceHeight);
  if (!tableFbo_) glGenFramebuffers(1, &tableFbo_);  // not with the texture: an upload may have made it
  uploadSkyParams(bakeProgram_);
  const GLuint table[1] = {tableTexture_};
  if (!drawIntoTextures(tableFbo_, table, 1, vao_, tableWidth_, tableHeight_)) {
    *error = "an RGBA32F framebuffer for the transmittance table is not supported";
    return false;
  }
  return true;
}

// The lut tier's view table, baked in one pass into its three planes from the model's
// viewTableBakeTexel (which reads the transmittance table), then bound for the sky pass.
bool GpuSkyRenderer::bakeViewTable(std::string* error) {
  // Linked once per set of features (setStyle drops it when they change), not per edit.
  if (!viewProgram_) {
    viewProgram_ = linkProgram(glslVersion_, assembleViewTableBakeShader(features_, glslVersion_), error);
    if (!viewProgram_) return false;
  }
  const int w = std::max(viewTableWidth_, 2), h = std::max(viewTableHeight_ + (viewTableHeight_ & 1), 2);
  if (!viewTextures_[0] || viewWidth_ != w || viewHeight_ != h) {
    if (!viewTextures_[0]) glGenTextures(kViewPlanes, viewTextures_);
    if (!viewFbo_) glGenFramebuffers(1, &viewFbo_);
    viewWidth_ = w;
    viewHeight_ = h;
    for (int i = 0; i < kViewPlanes; ++i) allocateTableTexture(viewTextures_[i], kViewUnit + i, w, h, GL_LINEAR);  // fetched, or filtered by previews
  }
  uploadSkyParams(viewProgram_);
  glUniform1i(uniformOf(viewProgram_, "uTransmittance"), kTableUnit);
  bindOnUnits({{kTableUnit, tableTexture_}});
  bindMultipleScattering();
  if (!drawIntoTextures(viewFbo_, viewTextures_, kViewPlanes, vao_, w, h)) {
    *error = "four RGBA32F render targets for the view table are not supported";
    return false;
  }
  viewBakedWidth_ = viewTableWidth_;
  viewBakedHeight_ = viewTableHeight_;
  return true;
}

// Previews: the preview table from the view table just baked (previewTableTexel), and the sun
// disk's transmittance along the ray to the sun's centre and its rate with the zenith cosine
// across the disk (previewRadiance), integrated here once per edit.
bool GpuSkyRenderer::bakePreviewTable(std::string* error) {
  if (!previewProgram_) {
    previewProgram_ = linkProgram(glslVersion_, assemblePreviewTableShader(features_, glslVersion_), error);
    if (!previewProgram_) return false;
  }
  if (!previewTextures_[0]) {
    glGenTextures(2, previewTextures_);
    glGenFramebuffers(1, &previewFbo_);
  }
  // Allocated with the view table's size, again only when bakeViewTable has changed it.
  if (previewWidth_ != viewWidth_ || previewHeight_ != viewHeight_) {
    for (int i = 0; i < 2; ++i) allocateTableTexture(previewTextures_[i], kPreviewUnit + i, viewWidth_, viewHeight_, GL_LINEAR);
    previewWidth_ = viewWidth_;
    previewHeight_ = viewHeight_;
  }
  uploadSkyParams(previewProgram_);
  bindOnUnits({{kTableUnit, tableTexture_}});
  for (int i = 0; i < kViewPlanes; ++i) bindOnUnits({{kViewUnit + i, viewTextures_[i]}});
  if (!drawIntoTextures(previewFbo_, previewTextures_, 2, vao_, viewWidth_, viewHeight_)) {
    *error = "two RGBA32F render targets for the preview table are not supported";
    return false;
  }
  const gpu::SkyParams& p = sky_->floatParams();
  const float h = std::max(p.viewerAltitude, 0.0f);
  const auto toSun = [&](float mu) {
    mu = std::clamp(mu, -1.0f, 1.0f);
    if (gpu::rayHitsGround(p.planetRadius, h, mu)) return glm::vec3(0.0f);
    return glm::exp(-gpu::opticalDepthToTop(p, h, mu, 256));
  };
  const float elevation = std::asin(std::clamp(p.sunDirection.y, -1.0f, 1.0f));
  const float muC = p.sunDirection.y, muHi = std::sin(std::min(elevation + p.sunAngularRadius, 1.5707963f));
  previewSunTransmittance_ = toSun(muC);
  previewSunTransmittanceSlope_ = muHi > muC ? (toSun(muHi) - previewSunTransmittance_) / (muHi - muC) : glm::vec3(0.0f);
  return true;
}

// The multiple-scattering table, baked on the GPU in the model's two passes (which read the
// transmittance table): the second order and its moments (multipleScatteringBakeSums), then
// psi_ms from the second order (multipleScatteringOrderBakeTexel); then bound for the sky pass
// and the view-table bake.
bool GpuSkyRenderer::bakeMultipleScattering(std::string* error) {
  if (!msProgram_) {
    msProgram_ = linkProgram(glslVersion_, assembleMultipleScatteringBakeShader(features_, glslVersion_), error);
    if (!msProgram_) return false;
  }
  if (!msOrderProgram_) {
    msOrderProgram_ = linkProgram(glslVersion_, assembleMultipleScatteringOrderBakeShader(features_, glslVersion_), error);
    if (!msOrderProgram_) return false;
  }
  ensureMultipleScatteringTextures();
  if (!msFbo_) glGenFramebuffers(1, &msFbo_);  // not with the textures: an upload may have made them
  uploadSkyParams(msProgram_);
  glUniform1i(uniformOf(msProgram_, "uTransmittance"), kTableUnit);
  bindOnUnits({{kTableUnit, tableTexture_}});
  const GLuint first[4] = {msSecondTexture_, msTextures_[1], msTextures_[2], msTextures_[3]};
  if (!drawIntoTextures(msFbo_, first, 4, vao_, kMsTableWidth, kMsTableHeight)) {
    *error = "four RGBA32F render targets for the multiple-scattering table are not supported";
    return false;
  }
  uploadSkyParams(msOrderProgram_);
  glUniform1i(uniformOf(msOrderProgram_, "uTransmittance"), kTableUnit);
  glUniform1i(uniformOf(msOrderProgram_, "uMultipleScatteringOrder"), kMsOrderUnit);
  bindOnUnits({{kTableUnit, tableTexture_}, {kMsOrderUnit, msSecondTexture_}});
  if (!drawIntoTextures(msFbo_, &msTextures_[0], 1, vao_, kMsTableWidth, kMsTableHeight)) {
    *error = "an RGBA32F render target for the multiple-scattering table is not supported";
    return false;
  }
  return true;
}

void GpuSkyRenderer::bindMultipleScattering() {
  if (!msTextures_[0]) return;
  for (int i = 0; i < kMsPlaneCount; ++i) bindOnUnits({{kMsUnits[i], msTextures_[i]}});
}

// The textures the bakes and the uploads fill, made (or re-sized) on first need.
void GpuSkyRenderer::ensureTransmittanceTexture(int width, int height) {
  if (tableTexture_ && tableWidth_ == width && tableHeight_ == height) return;
  if (!tableTexture_) glGenTextures(1, &tableTexture_);
  tableWidth_ = width;
  tableHeight_ = height;
  allocateTableTexture(tableTexture_, kTableUnit, tableWidth_, tableHeight_, GL_LINEAR);  // fetched, or filtered by previews
}
void GpuSkyRenderer::ensureMultipleScatteringTextures() {
  if (msTextures_[0]) return;
  glGenTextures(kMsPlaneCount, msTextures_);
  glGenTextures(1, &msSecondTexture_);
  // The sky passes filter the planes; the second pass fetches the second order.
  for (int i = 0; i < kMsPlaneCount; ++i)
    allocateTableTexture(msTextures_[i], kMsUnits[i], kMsTableWidth, kMsTableHeight, GL_LINEAR);
  allocateTableTexture(msSecondTexture_, kMsOrderUnit, kMsTableWidth, kMsTableHeight, GL_NEAREST);
}

namespace {
// A w x h block of RGB texels from `first` (a row stride of `stride` texels), as RGBA (alpha 1,
// as the bakes write it), into the texture.
void uploadRgbRows(GLuint texture, int unit, int w, int h, const glm::vec3* first, size_t stride) {
  std::vector<float> rgba(size_t(w) * size_t(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec3& t = first[size_t(y) * stride + size_t(x)];
      float* o = &rgba[(size_t(y) * size_t(w) + size_t(x)) * 4];
      o[0] = t.r;
      o[1] = t.g;
      o[2] = t.b;
      o[3] = 1.0f;
    }
  glActiveTexture(GLenum(GL_TEXTURE0 + unit));
  glBindTexture(GL_TEXTURE_2D, texture);
  GLint previousAlignment = 4;
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &previousAlignment);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
  glPixelStorei(GL_UNPACK_ALIGNMENT, previousAlignment);
  glActiveTexture(GL_TEXTURE0);
}
}  // namespace

void GpuSkyRenderer::uploadTransmittance(const TransmittanceTable& table) {
  ensureTransmittanceTexture(table.width, table.height);
  uploadRgbRows(tableTexture_, kTableUnit, table.width, table.height, table.texels.data(), size_t(table.width));
}

// The CPU's layout (lut.h): each row every plane in turn.
void GpuSkyRenderer::uploadMultipleScattering(const MultipleScatteringTable& table) {
  ensureMultipleScatteringTextures();
  for (int i = 0; i < kMsPlaneCount; ++i)
    uploadRgbRows(msTextures_[i], kMsUnits[i], kMsTableWidth, kMsTableHeight,
                  table.texels.data() + size_t(i) * size_t(kMsTableWidth), size_t(table.width));
}

// A table of one float per texel, fetched by texel and filtered in the shader (the baked noise,
// the shadow map): created on first use, on `unit`.
void GpuSkyRenderer::uploadFetchedFloats(unsigned& texture, int unit, int width, int height, const float* texels) {
  if (!texture) glGenTextures(1, &texture);
  glActiveTexture(GLenum(GL_TEXTURE0 + unit));
  glBindTexture(GL_TEXTURE_2D, texture);
  GLint previousAlignment = 4;
  glGetIntegerv(GL_UNPACK_ALIGNMENT, &previousAlignment);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, texels);
  glPixelStorei(GL_UNPACK_ALIGNMENT, previousAlignment);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glActiveTexture(GL_TEXTURE0);
}

// The style's baked cloud noise, the CPU's texels as they are (the CPU's cloudNoiseTexel reads the
// same volume): uploaded when its key (seed, cells, octaves) differs from the one uploaded.
void GpuSkyRenderer::uploadCloudNoise() {
  const CloudNoiseKey key = cloudNoiseKey(*sky_->floatPattern());
  if (cloudNoiseTexture_ && key == cloudNoiseKey_) return;
  const std::shared_ptr<const CloudNoiseVolume> volume = cloudNoiseVolumeFor(key);
  uploadFetchedFloats(cloudNoiseTexture_, kCloudNoiseUnit, gpu::kCloudNoiseAtlasWidth, gpu::kCloudNoiseAtlasHeight,
                      volume->texels.data());
  cloudNoiseKey_ = key;
}

// The layer's shadow map, the evaluator's texels as they are (the CPU reads the same map).
void GpuSkyRenderer::uploadCloudShadowMap() {
  const CloudShadowMap* map = sky_->cloudShadowMap();
  if (map)
    uploadFetchedFloats(cloudShadowTexture_, kCloudShadowMapUnit, gpu::kCloudShadowMapWidth, gpu::kCloudShadowMapHeight,
                        map->texels.data());
}

void GpuSkyRenderer::bindTables() {
  if (features_.cloudNoise && cloudNoiseTexture_) bindOnUnits({{kCloudNoiseUnit, cloudNoiseTexture_}});
  if (features_.cloudAirShadow && cloudShadowTexture_) bindOnUnits({{kCloudShadowMapUnit, cloudShadowTexture_}});
  if (panoramaTexture_) bindOnUnits({{kCloudPanoramaUnit, panoramaTexture_}});
  if (!tableTexture_ || (features_.tier != gpu::kModelLut && !features_.multipleScattering)) return;
  bindOnUnits({{kTableUnit, tableTexture_}});
  if (features_.multipleScattering) bindMultipleScattering();
  if (features_.viewTable && viewTextures_[0])
    for (int i = 0; i < kViewPlanes; ++i) bindOnUnits({{kViewUnit + i, viewTextures_[i]}});
  if (features_.viewTableOnly && previewTextures_[0])
    for (int i = 0; i < 2; ++i) bindOnUnits({{kPreviewUnit + i, previewTextures_[i]}});
}

namespace {
// The RGB of a w x h RGBA32F texture on `unit`.
std::vector<glm::vec3> readTableTexture(GLuint texture, int unit, int w, int h) {
  std::vector<float> rgba(size_t(w) * size_t(h) * 4);
  GLint active = GL_TEXTURE0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  glActiveTexture(GLenum(GL_TEXTURE0 + unit));
  glBindTexture(GL_TEXTURE_2D, texture);
  GLint previousAlignment = 4;
  glGetIntegerv(GL_PACK_ALIGNMENT, &previousAlignment);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, rgba.data());
  glPixelStorei(GL_PACK_ALIGNMENT, previousAlignment);
  glActiveTexture(GLenum(active));
  std::vector<glm::vec3> out(size_t(w) * size_t(h));
  for (size_t i = 0; i < out.size(); ++i) out[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]};
  return out;
}
}  // namespace

TransmittanceTable GpuSkyRenderer::readTable(bool baked, unsigned texture, int unit, int width, int height) {
  TransmittanceTable t;
  if (!baked || !texture) return t;
  if (ownedContext_) ownedContext_->makeCurrent();
  t.width = width;
  t.height = height;
  t.texels = readTableTexture(texture, unit, width, height);
  return t;
}

TransmittanceTable GpuSkyRenderer::readTransmittanceTable() {
  return readTable(features_.tier == gpu::kModelLut, tableTexture_, kTableUnit, tableWidth_, tableHeight_);
}

MultipleScatteringTable GpuSkyRenderer::readMultipleScatteringTable() {
  // The CPU's layout: each row every plane in turn (lut.h).
  TransmittanceTable planes[kMsPlaneCount];
  for (int i = 0; i < kMsPlaneCount; ++i) {
    planes[i] = readTable(features_.multipleScattering, msTextures_[i], kMsUnits[i], kMsTableWidth, kMsTableHeight);
    if (planes[i].texels.empty()) return {};
  }
  MultipleScatteringTable t;
  t.width = kMsPlaneCount * kMsTableWidth;
  t.height = kMsTableHeight;
  t.texels.reserve(size_t(t.width) * size_t(t.height));
  for (int y = 0; y < kMsTableHeight; ++y)
    for (const TransmittanceTable& plane : planes) {
      const auto first = plane.texels.begin() + std::ptrdiff_t(y) * kMsTableWidth;
      t.texels.insert(t.texels.end(), first, first + kMsTableWidth);
    }
  return t;
}

ViewTable GpuSkyRenderer::readViewTable() {
  ViewTable v;
  if (!features_.viewTable || !viewTextures_[0]) return v;
  if (ownedContext_) ownedContext_->makeCurrent();
  v.width = viewWidth_;
  v.height = viewHeight_;
  for (int i = 0; i < kViewPlanes; ++i) v.planes[i] = readTableTexture(viewTextures_[i], kViewUnit + i, v.width, v.height);
  return v;
}

void GpuSkyRenderer::uploadSkyParams(unsigned program) {
  // The evaluator's parameters, but for the tables as this renderer baked them: the view
  // table's size and the sun it was baked for (which the sky pass finds again as dot(sun, uUp)
  // with uUp = +Y), and the multiple-scattering table's size.
  gpu::SkyParams p = sky_->floatParams();
  p.viewTableWidth = features_.viewTable ? viewWidth_ : 0;
  p.viewTableHeight = features_.viewTable ? viewHeight_ : 0;
  p.viewTableMuS = std::clamp(p.sunDirection.y, -1.0f, 1.0f);
  p.msTableWidth = features_.multipleScattering ? kMsTableWidth : 0;
  p.msTableHeight = features_.multipleScattering ? kMsTableHeight : 0;
  glUseProgram(program);
  const auto set = [&](const char* n, const auto& v) {
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, int>) glUniform1i(uniformOf(program, n), v);
    else if constexpr (std::is_same_v<T, float>) glUniform1f(uniformOf(program, n), v);
    else glUniform3f(uniformOf(program, n), v.x, v.y, v.z);
  };
  // Every field of the struct (AOAS_SKY_PARAMS_FIELDS, its own list).
#define AOAS_UPLOAD_FIELD(type, name) set("uSky." #name, p.name);
  AOAS_SKY_PARAMS_FIELDS(AOAS_UPLOAD_FIELD)
#undef AOAS_UPLOAD_FIELD
  auto i1 = [&](const char* n, int v) { glUniform1i(uniformOf(program, n), v); };
  auto f3 = [&](const char* n, const glm::vec3& v) { glUniform3f(uniformOf(program, n), v.x, v.y, v.z); };
  // The tables' samplers (absent, -1, where a pass does not read them).
  i1("uTransmittance", kTableUnit);
  i1("uCloudNoise", kCloudNoiseUnit);
  i1("uCloudShadowMap", kCloudShadowMapUnit);
  i1("uCloudPanorama", kCloudPanoramaUnit);
  for (int i = 0; i < kViewPlanes; ++i) i1(kViewSamplers[i], kViewUnit + i);
  for (int i = 0; i < 2; ++i) i1(kPreviewSamplers[i], kPreviewUnit + i);
  f3("uSunTransmittance", previewSunTransmittance_);
  f3("uSunTransmittanceSlope", previewSunTransmittanceSlope_);
  for (int i = 0; i < kMsPlaneCount; ++i) i1(kMsSamplers[i], kMsUnits[i]);
  f3("uUp", glm::vec3(0.0f, 1.0f, 0.0f));
  // The pattern layer goes in a uniform buffer (14 KB, std140 == the C++ layout, see
  // pattern.h's static_asserts), bound at point 1.
  const GLuint block = glGetUniformBlockIndex(program, "PatternBlock");
  if (block != GL_INVALID_INDEX && sky_->floatPattern()) {
    constexpr GLuint kPatternBinding = 1;
    if (!patternUbo_) glGenBuffers(1, &patternUbo_);
    glBindBuffer(GL_UNIFORM_BUFFER, patternUbo_);
    const gpu::PatternParams q = patternBlock();
    glBufferData(GL_UNIFORM_BUFFER, sizeof(gpu::PatternParams), &q, GL_STATIC_DRAW);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);
    glUniformBlockBinding(program, block, kPatternBinding);
    glBindBufferBase(GL_UNIFORM_BUFFER, kPatternBinding, patternUbo_);
  }
}

gpu::PatternParams GpuSkyRenderer::patternBlock() const {
  gpu::PatternParams q = *sky_->floatPattern();
  if (cloudTierOverride_) {
    const CloudTierSettings t = cloudTierSettings(*cloudTierOverride_);
    q.cloudStepScale = float(t.stepScale);
    q.cloudShadowSteps = t.shadowSteps;
    q.cloudTier = cloudTierId(*cloudTierOverride_);
  }
  return q;
}

bool GpuSkyRenderer::setCloudTierOverride(std::optional<CloudTier> tier) {
  if (tier == CloudTier::Auto) tier.reset();
  cloudTierOverride_ = tier;
  const gpu::PatternParams* style = sky_ ? sky_->floatPattern() : nullptr;
  if (!style) return false;
  const gpu::PatternParams q = patternBlock();
  if (patternUbo_) {
    glBindBuffer(GL_UNIFORM_BUFFER, patternUbo_);
    glBufferSubData(GL_UNIFORM_BUFFER, 0, sizeof(gpu::PatternParams), &q);
    glBindBuffer(GL_UNIFORM_BUFFER, 0);
  }
  return style->cloudsEnabled != 0 && style->cloudProjection == gpu::kCloudProjectionLayer &&
         (q.cloudStepScale != style->cloudStepScale || q.cloudShadowSteps != style->cloudShadowSteps);
}

void GpuSkyRenderer::setCloudPanoramaWidth(int width, bool readWhileFilling) {
  if (ownedContext_) ownedContext_->makeCurrent();
  panoramaAskedWidth_ = std::max(width, 0);
  panoramaReadWhileFilling_ = readWhileFilling;
  const bool wanted = panoramaAskedWidth_ > 0 && features_.cloudLayer;
  const int w = std::min(2 * (panoramaAskedWidth_ / 2), maxSize_ > 0 ? maxSize_ : panoramaAskedWidth_);
  if (!wanted || w < 2) {
    if (panoramaTexture_) glDeleteTextures(1, &panoramaTexture_);
    panoramaTexture_ = 0;
    panoramaRows_ = 0;
    return;
  }
  if (panoramaTexture_ && panoramaWidth_ == w) return;
  if (!panoramaTexture_) glGenTextures(1, &panoramaTexture_);
  if (!panoramaFbo_) glGenFramebuffers(1, &panoramaFbo_);
  panoramaWidth_ = w;
  panoramaHeight_ = w / 2;
  panoramaRows_ = 0;
  allocateTableTexture(panoramaTexture_, kCloudPanoramaUnit, panoramaWidth_, panoramaHeight_, GL_NEAREST);
}

ViewTableRead GpuSkyRenderer::cloudViewTableRead() const {
  // A pass that marches a cloud layer samples the sky at the clouds' altitudes, which a view
  // table (the viewer's) does not hold.
  return features_.clouds && cloudPanoramaMode() != 2 ? ViewTableRead::Integrate : ViewTableRead::FromFeatures;
}

void GpuSkyRenderer::countFirstDraw() {
  for (SkyPass& built : passes_)
    if (built.program == active_ && !built.drawn) {
      built.drawn = true;
      ++firstDraws_;
    }
}

int GpuSkyRenderer::cloudPanoramaMode() const {
  if (!panoramaTexture_ || panoramaRows_ <= 0) return 0;
  return panoramaRows_ >= panoramaHeight_ ? 2 : panoramaReadWhileFilling_ ? 1 : 0;
}

void GpuSkyRenderer::setPanoramaUniforms() {
  glUniform2f(uniform("uPanoramaSize"), float(panoramaWidth_), float(panoramaHeight_));
  glUniform1f(uniform("uPanoramaRows"), float(panoramaRows_));
}

int GpuSkyRenderer::fillCloudPanorama(int rows) {
  if (!panoramaTexture_ || panoramaRows_ >= panoramaHeight_ || rows < 1) return cloudPanoramaRows();
  if (ownedContext_) ownedContext_->makeCurrent();
  // The style's own tier, whatever the drafts march at.
  const std::optional<CloudTier> override = cloudTierOverride_;
  if (override) setCloudTierOverride(std::nullopt);
  if (useSkyPass({int(GpuProjection::View), false, -1, ViewTableRead::Integrate, true, true, 3})) {
    countFirstDraw();
    setPanoramaUniforms();
    // The band's rows only (the scissor), drawn through the bakes' own target helper.
    GLint box[4] = {0, 0, 0, 0};
    glGetIntegerv(GL_SCISSOR_BOX, box);
    const GLboolean scissorWas = glIsEnabled(GL_SCISSOR_TEST);
    const GLboolean blendWas = glIsEnabled(GL_BLEND);
    const int band = std::min(rows, panoramaHeight_ - panoramaRows_);
    glDisable(GL_BLEND);
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, panoramaRows_, panoramaWidth_, band);
    // The pass reads every table but the panorama it writes (unbound from its unit meanwhile).
    bindTables();
    bindOnUnits({{kCloudPanoramaUnit, 0}});
    if (drawIntoTextures(panoramaFbo_, &panoramaTexture_, 1, vao_, panoramaWidth_, panoramaHeight_))
      panoramaRows_ += band;
    else
      lastError_ = "the cloud panorama's framebuffer is incomplete";
    bindOnUnits({{kCloudPanoramaUnit, panoramaTexture_}});
    glScissor(box[0], box[1], box[2], box[3]);
    if (!scissorWas) glDisable(GL_SCISSOR_TEST);
    if (blendWas) glEnable(GL_BLEND);
  } else {
    std::fprintf(stderr, "aoas: %s\n", lastError_.c_str());
  }
  if (override) setCloudTierOverride(override);
  return cloudPanoramaRows();
}

bool GpuSkyRenderer::groundInView(GpuProjection projection, const ViewBasis& b) const {
  if ((keep_ & kKeepGroundInView) || projection != GpuProjection::View) return true;
  return groundPossibleInView(b.forward, b.right, b.down);
}

void GpuSkyRenderer::setViewUniforms(const ViewBasis& b, double yawRadians) {
  glUniform3f(uniform("uForward"), float(b.forward.x), float(b.forward.y), float(b.forward.z));
  glUniform3f(uniform("uRight"), float(b.right.x), float(b.right.y), float(b.right.z));
  glUniform3f(uniform("uDown"), float(b.down.x), float(b.down.y), float(b.down.z));
  glUniform1f(uniform("uYaw"), float(yawRadians));
}

RgbImage GpuSkyRenderer::renderView(const ViewBasis& b, int width, int height, const ProgressFn& progress) {
  return renderOffscreen(GpuProjection::View, b, 0.0, width, height, progress);
}

RgbImage GpuSkyRenderer::renderEquirect(int width, int height, double yawRadians, const ProgressFn& progress) {
  return renderOffscreen(GpuProjection::Equirect, {}, yawRadians, width, height, progress);
}

RgbImage GpuSkyRenderer::renderDome(int size, const ProgressFn& progress) {
  return renderOffscreen(GpuProjection::Dome, {}, 0.0, size, size, progress);
}

namespace {
// The pixels (GL, origin bottom-left, in a width x height view by basis) that the sun disk of
// angular radius alpha around `sun` can touch (its soft edge ends at 1.05 alpha), with a margin:
// {x0, y0, x1, y1}, x1 <= x0 when none; nullopt when the disk reaches behind the view's plane.
std::optional<glm::ivec4> sunDiskPixels(const ViewBasis& b, const glm::dvec3& sun, double alpha, int width, int height) {
  const glm::dvec3 F = b.forward, R = b.right, D = b.down;
  const double ff = glm::dot(F, F), rr = glm::dot(R, R), dd = glm::dot(D, D);
  const glm::dvec3 u = glm::normalize(glm::abs(sun.y) < 0.9 ? glm::cross(sun, glm::dvec3(0, 1, 0)) : glm::cross(sun, glm::dvec3(1, 0, 0)));
  const glm::dvec3 w = glm::cross(sun, u);
  const double r = std::min(1.1 * alpha + 1e-3, 3.14159265358979323846 / 2.0);
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  for (int k = 0; k <= 64; ++k) {  // the centre, then 64 points on the edge
    const double phi = 2.0 * 3.14159265358979323846 * k / 64.0;
    const glm::dvec3 v = k == 0 ? sun : sun * std::cos(r) + (u * std::cos(phi) + w * std::sin(phi)) * std::sin(r);
    const double vf = glm::dot(v, F);
    if (!(vf > 1e-3 * std::sqrt(ff))) return std::nullopt;
    const double a = glm::dot(v, R) * ff / (vf * rr), c = glm::dot(v, D) * ff / (vf * dd);
    const double px = 0.5 * (a + 1.0) * width, py = (1.0 - 0.5 * (c + 1.0)) * height;
    x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
  }
  // A margin for the chords between the edge points and a pixel's own width.
  const double m = 3.0 + 0.02 * std::max(x1 - x0, y1 - y0);
  const auto clampTo = [](double v, int n) { return int(std::clamp(v, 0.0, double(n))); };
  return glm::ivec4(clampTo(std::floor(x0 - m), width), clampTo(std::floor(y0 - m), height), clampTo(std::ceil(x1 + m), width),
                    clampTo(std::ceil(y1 + m), height));
}
}  // namespace

void GpuSkyRenderer::draw(GpuProjection projection, const ViewBasis& basis, double yawRadians, int x, int y,
                          int width, int height, bool linear) {
  // A preview of a square view draws its sky without the sun disk, then only the disk's pixels
  // again with it (the same shader otherwise, so those pixels are what one pass would draw): on
  // a software rasteriser the disk's code costs every pixel (~3.5 ms a 1280 x 720 frame).
  const gpu::SkyParams& p = sky_->floatParams();
  const bool previewView = features_.viewTableOnly && projection == GpuProjection::View && sunDiskPass_;
  const bool noDisk = !(p.sunAngularRadius > 0.0f) || p.sunDiskRadiance == glm::vec3(0.0f);
  std::optional<glm::ivec4> disk;
  if (previewView && !noDisk) disk = sunDiskPixels(basis, glm::dvec3(p.sunDirection), p.sunAngularRadius, width, height);
  const bool split = previewView && (noDisk || disk.has_value());
  const auto pass = [&](bool sunDisk) {
    if (!useSkyPass({int(projection), !linear, linear ? -1 : toneOperatorId(tonemap_.op), cloudViewTableRead(),
                     groundInView(projection, basis), sunDisk, cloudPanoramaMode()})) {
      std::fprintf(stderr, "aoas: %s\n", lastError_.c_str());
      return;
    }
    countFirstDraw();
    setViewUniforms(basis, yawRadians);
    glUniform1f(uniform("uExposure"), float(tonemap_.exposure));
    glUniform1i(uniform("uToneOperator"), toneOperatorId(tonemap_.op));
    glUniform2f(uniform("uImageSize"), float(width), float(height));
    glUniform2f(uniform("uTileOffset"), float(-x), float(-y));
    glUniform1i(uniform("uRowsDown"), 0);
    setPanoramaUniforms();
    glViewport(x, y, width, height);
    bindTables();
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  };
  pass(!split);
  if (split && disk && (*disk)[2] > (*disk)[0] && (*disk)[3] > (*disk)[1]) {
    const GLboolean scissorWas = glIsEnabled(GL_SCISSOR_TEST);
    GLint box[4];
    glGetIntegerv(GL_SCISSOR_BOX, box);
    glm::ivec4 r(x + (*disk)[0], y + (*disk)[1], x + (*disk)[2], y + (*disk)[3]);
    if (scissorWas) r = glm::ivec4(glm::max(glm::ivec2(r), glm::ivec2(box[0], box[1])),
                                   glm::min(glm::ivec2(r[2], r[3]), glm::ivec2(box[0] + box[2], box[1] + box[3])));
    glEnable(GL_SCISSOR_TEST);
    glScissor(r[0], r[1], std::max(r[2] - r[0], 0), std::max(r[3] - r[1], 0));
    pass(true);
    glScissor(box[0], box[1], box[2], box[3]);
    if (!scissorWas) glDisable(GL_SCISSOR_TEST);
  }
}

// Offscreen renders go through kTileSize tiles read straight into their place in the image.
// The lut tier with its view table draws each tile in two passes: the table where it is
// exact (the other pixels discarded, the drawn ones marked in the stencil), then the
// integration on the unmarked pixels only: a software rasteriser runs all of a shader's code
// whether a branch is taken or not, and skips the pixels a stencil test rejects.
RgbImage GpuSkyRenderer::renderOffscreen(GpuProjection projection, const ViewBasis& basis, double yawRadians,
                                         int width, int height, const ProgressFn& progress) {
  if (ownedContext_) ownedContext_->makeCurrent();
  const bool twoPass = features_.viewTable && !features_.viewTableOnly;
  const bool ground = groundInView(projection, basis);
  std::vector<SkyPassVariant> variants;
  if (twoPass)
    variants = {{int(projection), false, -1, ViewTableRead::TableWhereExact, ground},
                {int(projection), false, -1, ViewTableRead::Integrate, ground}};
  else
    variants = {{int(projection), false, -1, cloudViewTableRead(), ground, true, cloudPanoramaMode()}};
  for (const SkyPassVariant& v : variants) {
    if (!useSkyPass(v)) return RgbImage{width, height, {}};  // empty: the caller reports lastError()
    setPanoramaUniforms();
    setViewUniforms(basis, yawRadians);
    glUniform1i(uniform("uRowsDown"), 1);
    glUniform2f(uniform("uImageSize"), float(width), float(height));
  }
  RgbImage image{width, height, std::vector<float>(size_t(width) * size_t(height) * 3)};
  GLint previous = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  GLint viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_VIEWPORT, viewport);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  bindTables();
  glBindVertexArray(vao_);
  // Rows already top first, RGB packed: no staging copy of the 100+ MB a large panorama holds.
  GLint previousRowLength = 0, previousAlignment = 4;
  glGetIntegerv(GL_PACK_ROW_LENGTH, &previousRowLength);
  glGetIntegerv(GL_PACK_ALIGNMENT, &previousAlignment);
  glPixelStorei(GL_PACK_ROW_LENGTH, width);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  if (twoPass) glEnable(GL_STENCIL_TEST);
  const int tilesX = (width + kTileSize - 1) / kTileSize, tilesY = (height + kTileSize - 1) / kTileSize;
  int done = 0;
  for (int ty = 0; ty < tilesY; ++ty) {
    for (int tx = 0; tx < tilesX; ++tx) {
      const int x0 = tx * kTileSize, y0 = ty * kTileSize;  // y0: the tile's first image row
      const int w = std::min(kTileSize, width - x0), h = std::min(kTileSize, height - y0);
      glViewport(0, 0, w, h);
      if (twoPass) {
        glClearStencil(0);
        glClear(GL_STENCIL_BUFFER_BIT);
      }
      for (size_t k = 0; k < variants.size(); ++k) {
        if (twoPass) {
          glStencilFunc(k == 0 ? GL_ALWAYS : GL_EQUAL, k == 0 ? 1 : 0, 0xff);
          glStencilOp(GL_KEEP, GL_KEEP, k == 0 ? GL_REPLACE : GL_KEEP);
        }
        useSkyPass(variants[k]);
        glUniform2f(uniform("uTileOffset"), float(x0), float(y0));
        glDrawArrays(GL_TRIANGLES, 0, 3);
      }
      glReadPixels(0, 0, w, h, GL_RGB, GL_FLOAT, &image.pixels[(size_t(y0) * width + x0) * 3]);
      if (progress) progress(double(++done) / (tilesX * tilesY));
    }
  }
  if (twoPass) glDisable(GL_STENCIL_TEST);
  glPixelStorei(GL_PACK_ROW_LENGTH, previousRowLength);
  glPixelStorei(GL_PACK_ALIGNMENT, previousAlignment);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  return image;
}

std::unique_ptr<SkyRenderer> makeGpuRenderer(const Style& style, std::optional<ModelTier> tier, std::string* error) {
  return GpuSkyRenderer::createHeadless(style, tier, error);
}

}  // namespace sky

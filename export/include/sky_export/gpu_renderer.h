// The GPU backend, for the exporter (headless EGL) and the editor (in the window's own GL
// context): the shared model as a fragment shader over a full-screen triangle. Offscreen
// renders go through tiles of an RGBA32F framebuffer and are read back; previews draw
// tone-mapped sRGB straight into the caller's framebuffer.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sky_core/evaluator.h"
#include "sky_export/gl_context.h"
#include "sky_export/renderer.h"
#include "sky_export/shader_assembly.h"

namespace sky {

enum class GpuProjection { View = 0, Equirect = 1, Dome = 2 };

// The editor's cloud panorama (GpuSkyRenderer::setCloudPanoramaWidth): 2048 x 1024 texels, 0.18
// degrees a column, finer than that in rows towards the horizon (32 MiB of RGBA32F).
inline constexpr int kEditorCloudPanoramaWidth = 2048;

class GpuSkyRenderer final : public SkyRenderer {
 public:
  // Makes its own headless EGL context.
  static std::unique_ptr<GpuSkyRenderer> createHeadless(const Style& style, std::optional<ModelTier> tier,
                                                        std::string* error);
  // Uses the GL context current on this thread (e.g. the editor's GLFW window); that
  // context must outlive the renderer and be current whenever the renderer is used.
  static std::unique_ptr<GpuSkyRenderer> createInCurrentContext(const Style& style, std::optional<ModelTier> tier,
                                                                std::string* error);
  ~GpuSkyRenderer() override;

  // Switches to another style; the shader is rebuilt only when the compiled-in features
  // change (tier, ambiguity, clouds). Returns false with *error when the shader fails.
  bool setStyle(const Style& style, std::optional<ModelTier> tier, std::string* error);
  const SkyEvaluator& evaluator() const { return *sky_; }
  // Keeps features compiled in even where the style or the view does not need them (tests
  // compare the builds, the bench times them); takes effect at the next setStyle.
  enum KeepCompiledIn : unsigned {
    kKeepMieAndOzone = 1,
    kKeepShadowTest = 2,     // the planet's shadow tests, with the sun high
    kKeepGroundModes = 4,    // every ground mode, switched by a uniform
    kKeepGroundInView = 8,   // the ground, in a view that cannot see it
    kKeepAll = 15,
  };
  void setKeepCompiledIn(unsigned mask) { keep_ = mask; }
  void setCompileAllFeatures(bool all) { keep_ = all ? unsigned(kKeepAll) : 0u; }
  // The lut tier draws from a view table of this size baked per style (one filtered read
  // per pixel; sky_model.glsl, "view table"): kViewTableWidth x kViewTableHeight by default,
  // previews kPreviewViewTable*; 0 x 0 integrates every pixel. Takes effect at the next setStyle.
  // `previewOnly`: filter the table everywhere, never integrate (faster on a software
  // rasteriser; only the twilight shadow's edge differs, by up to a few percent).
  void setViewTableSize(int width, int height, bool previewOnly = false) {
    viewTableWidth_ = width;
    viewTableHeight_ = height;
    viewTableOnly_ = previewOnly;
  }
  bool drawsFromViewTable() const { return features_.viewTable; }
  // Marches the cloud layer at this tier instead of the style's (the editor's drafts: fast), or
  // at the style's own with nullopt, from the next draw on; the tiers are uniforms, so nothing
  // is rebuilt. Kept across setStyle. True when the layer is now marched at another tier than
  // the style's (a style with a cloud layer whose own tier differs).
  bool setCloudTierOverride(std::optional<CloudTier> tier);
  // The cloud panorama (pattern.glsl, "The cloud panorama"): for a style with a cloud layer, a
  // width x width / 2 table of the layer over the whole sphere that fillCloudPanorama fills, a band
  // of rows at a time, and that every draw and render reads once it is complete, so that a new
  // view costs a lookup, not a march (a preview then draws the clear sky's preview under it).
  // `readWhileFilling`: also read the rows filled so far, marching the rest (a third program; on
  // a software rasteriser its first build costs seconds). 0: none (exports: the layer is always
  // marched). Each setStyle that changes the sky's or the layer's parameters empties it, so no
  // view ever reads a table of another style.
  void setCloudPanoramaWidth(int width, bool readWhileFilling = false);
  // Fills up to `rows` more rows (from the nadir up) at the style's own cloud tier; returns the
  // rows now filled. Nothing to do (0) without a panorama.
  int fillCloudPanorama(int rows);
  int cloudPanoramaRows() const { return panoramaRows_; }
  int cloudPanoramaHeight() const { return panoramaTexture_ ? panoramaHeight_ : 0; }
  int cloudPanoramaWidthInUse() const { return panoramaTexture_ ? panoramaWidth_ : 0; }
  // Whether the panorama is complete, so that draws read the layer from it and march nothing.
  bool cloudPanoramaComplete() const { return panoramaTexture_ && panoramaRows_ >= panoramaHeight_; }
  // Previews draw the sun disk in a second pass over its pixels (draw()); false: in one pass
  // (for tests: both must draw the same pixels).
  void setSunDiskPass(bool on) { sunDiskPass_ = on; }
  // Where the tables come from. Auto: a style with multiple scattering on a software rasteriser
  // (llvmpipe, softpipe, SwiftShader) uploads the transmittance and psi_ms tables its evaluator
  // has already baked on the CPU (the ground ambient reads them), instead of baking them again:
  // llvmpipe runs the 40 x 24 psi pass as one tile on one thread, preparing every texel's rays
  // itself (~65 ms an edit, against none). Elsewhere, and for the transmittance table of a style
  // without it, the GPU bakes them in its own passes (Gpu forces that everywhere, Cpu the upload
  // wherever the evaluator has the tables). Takes effect at the next setStyle.
  enum class TableSource { Auto, Gpu, Cpu };
  void setTableSource(TableSource source) {
    tableSourceChanged_ = tableSourceChanged_ || source != tableSource_;
    tableSource_ = source;
  }
  // Whether the tables now bound were uploaded from the CPU (else baked on the GPU).
  bool tablesFromCpu() const { return tablesFromCpu_; }
  bool softwareRasteriser() const { return softwareRasteriser_; }
  // The lut tier's transmittance table as the GPU baked it (empty for other tiers).
  TransmittanceTable readTransmittanceTable();
  // Its view table as the GPU baked it, planes encoded as stored (empty when not drawn from one).
  ViewTable readViewTable();
  // psi_ms as the GPU baked it (empty when the style has no multiple scattering).
  MultipleScatteringTable readMultipleScatteringTable();

  Backend backend() const override { return Backend::Gpu; }
  std::string description() const override;
  std::string lastError() const override { return lastError_; }
  // How many sky passes draw() has drawn for the first time since they were built. A software
  // rasteriser compiles a program's code at its first draw (seconds on a cold shader cache), so
  // a timed draw during which this changed measured the compiler, not the sky (the editor drops
  // such a timing).
  int firstDraws() const { return firstDraws_; }
  int maxImageSize() const override { return maxSize_; }
  RgbImage renderView(const ViewBasis& basis, int width, int height, const ProgressFn& progress = {}) override;
  RgbImage renderEquirect(int width, int height, double yawRadians, const ProgressFn& progress = {}) override;
  RgbImage renderDome(int size, const ProgressFn& progress = {});

  // Draws into the currently bound framebuffer, in the viewport (x, y, width, height)
  // (GL pixels, origin bottom-left), tone-mapped to sRGB with the style's tonemap unless
  // `linear`. basis is read for GpuProjection::View, yawRadians for Equirect.
  void draw(GpuProjection projection, const ViewBasis& basis, double yawRadians, int x, int y, int width, int height,
            bool linear = false);

 private:
  GpuSkyRenderer() = default;
  bool initialise(const Style& style, std::optional<ModelTier> tier, std::string* error);
  // Makes the sky pass of this variant current (built on first use, given the style's
  // parameters when they changed); 0 with lastError_ set when its shader does not build.
  unsigned useSkyPass(const SkyPassVariant& variant, std::string* error = nullptr);
  bool bakeTransmittance(std::string* error);
  bool bakeViewTable(std::string* error);
  bool bakePreviewTable(std::string* error);
  bool bakeMultipleScattering(std::string* error);
  void ensureTransmittanceTexture(int width, int height);
  void ensureMultipleScatteringTextures();
  void bindMultipleScattering();  // its planes on their units
  // The evaluator's CPU tables, uploaded into the textures the bakes above would fill.
  void uploadTransmittance(const TransmittanceTable& table);
  void uploadMultipleScattering(const MultipleScatteringTable& table);
  void bindTables();
  // A baked RGB table read back (empty when not baked).
  TransmittanceTable readTable(bool baked, unsigned texture, int unit, int width, int height);
  void uploadSkyParams(unsigned program);
  void uploadCloudNoise();
  // The pattern block the passes read: the style's, at the override's cloud tier if any.
  gpu::PatternParams patternBlock() const;
  int uniform(const char* name) const;
  int uniformOf(unsigned program, const char* name) const;
  void setViewUniforms(const ViewBasis& basis, double yawRadians);
  // Whether a draw can show the ground (groundPossibleInView), else its pass compiles it out.
  bool groundInView(GpuProjection projection, const ViewBasis& basis) const;
  RgbImage renderOffscreen(GpuProjection projection, const ViewBasis& basis, double yawRadians, int width, int height,
                           const ProgressFn& progress);

  std::unique_ptr<HeadlessGlContext> ownedContext_;  // null when drawing in the caller's context
  std::unique_ptr<SkyEvaluator> sky_;  // the parameters (and ground ambient) exactly as the CPU has them
  Tonemap tonemap_;
  ShaderFeatures features_;
  std::string contextDescription_;
  struct SkyPass {
    SkyPassVariant variant;
    unsigned program = 0;
    unsigned paramsVersion = 0;  // the paramsVersion_ its uniforms hold
    bool drawn = false;          // by draw(), since it was built
  };
  std::vector<SkyPass> passes_;  // built for the current features_
  unsigned paramsVersion_ = 0;   // bumped by each setStyle
  int firstDraws_ = 0;
  unsigned active_ = 0;          // the program uniform() addresses
  std::string lastError_;
  unsigned vao_ = 0, texture_ = 0, fbo_ = 0, stencil_ = 0, patternUbo_ = 0;
  unsigned bakeProgram_ = 0, tableTexture_ = 0, tableFbo_ = 0;  // the lut tier's transmittance table
  int tableWidth_ = 0, tableHeight_ = 0;
  unsigned keep_ = 0;  // KeepCompiledIn
  int viewTableWidth_ = kViewTableWidth, viewTableHeight_ = kViewTableHeight;  // asked for
  bool viewTableOnly_ = false;
  bool sunDiskPass_ = true;
  std::optional<CloudTier> cloudTierOverride_;
  unsigned viewProgram_ = 0, viewFbo_ = 0, viewTextures_[4] = {0, 0, 0, 0};  // the lut tier's view table
  // The multiple-scattering table's two bake passes, its planes (lut.h) and its first pass's
  // second order.
  unsigned msProgram_ = 0, msOrderProgram_ = 0, msFbo_ = 0, msTextures_[4] = {0, 0, 0, 0}, msSecondTexture_ = 0;
  unsigned previewProgram_ = 0, previewFbo_ = 0, previewTextures_[2] = {0, 0};  // previews: the preview table
  // The cloud panorama: asked width, as allocated, its rows filled, and the parameters it holds.
  int panoramaAskedWidth_ = 0, panoramaWidth_ = 0, panoramaHeight_ = 0, panoramaRows_ = 0;
  bool panoramaReadWhileFilling_ = false;
  unsigned panoramaTexture_ = 0, panoramaFbo_ = 0;
  std::unique_ptr<gpu::PatternParams> panoramaPattern_;  // the layer of the last setStyle
  int cloudPanoramaMode() const;  // SkyPassVariant::cloudPanorama for the views drawn now
  ViewTableRead cloudViewTableRead() const;  // and how they read the view table
  void setPanoramaUniforms();
  // The active pass is drawn: counted in firstDraws_ the first time since it was built.
  void countFirstDraw();
  unsigned cloudNoiseTexture_ = 0;  // the baked cloud noise's atlas (pattern.h), as uploaded for cloudNoiseKey_
  CloudNoiseKey cloudNoiseKey_;
  unsigned cloudShadowTexture_ = 0;  // the layer's shadow map (pattern.h), the evaluator's, uploaded by setStyle
  void uploadCloudShadowMap();
  void uploadFetchedFloats(unsigned& texture, int unit, int width, int height, const float* texels);
  int previewWidth_ = 0, previewHeight_ = 0;  // as allocated
  glm::vec3 previewSunTransmittance_{0.0f}, previewSunTransmittanceSlope_{0.0f};  // previews: the sun disk's
  int viewWidth_ = 0, viewHeight_ = 0;                                      // as allocated
  int viewBakedWidth_ = 0, viewBakedHeight_ = 0;                            // as asked when baked
  int glslVersion_ = 450;
  int maxSize_ = 0;
  TableSource tableSource_ = TableSource::Auto;
  bool tableSourceChanged_ = false;  // since the last setStyle: re-make the tables
  bool tablesFromCpu_ = false;
  bool softwareRasteriser_ = false;  // from GL_RENDERER
};

}  // namespace sky

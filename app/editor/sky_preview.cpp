#include "editor/sky_preview.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>

namespace sky::editor {
namespace {

// Textures grow in steps so that resizing the window does not reallocate every frame.
constexpr int kTextureGranularity = 256;

int roundUp(int n, int step) { return (n + step - 1) / step * step; }
int pixels(double size) { return std::max(1, int(std::lround(size))); }

// The reference tier runs on the CPU only; the preview shows its GPU stand-in.
std::optional<ModelTier> previewTier(const Style& style) {
  if (style.render.model == ModelTier::Reference) return ModelTier::Integrated;
  return std::nullopt;
}

// Binds a canvas' framebuffer with the state the sky pass needs, and restores the caller's.
class CanvasBinding {
 public:
  explicit CanvasBinding(unsigned fbo) {
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFramebuffer_);
    glGetIntegerv(GL_VIEWPORT, previousViewport_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
  }
  ~CanvasBinding() {
    glDisable(GL_SCISSOR_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFramebuffer_));
    glViewport(previousViewport_[0], previousViewport_[1], previousViewport_[2], previousViewport_[3]);
  }
  CanvasBinding(const CanvasBinding&) = delete;
  CanvasBinding& operator=(const CanvasBinding&) = delete;

 private:
  GLint previousFramebuffer_ = 0;
  GLint previousViewport_[4] = {0, 0, 0, 0};
};

}  // namespace

std::unique_ptr<SkyPreview> SkyPreview::create(const Style& style, std::string* error) {
  std::unique_ptr<SkyPreview> preview(new SkyPreview());
  preview->renderer_ = GpuSkyRenderer::createInCurrentContext(style, previewTier(style), error);
  if (!preview->renderer_) return nullptr;
  // A lut sky previews from a smaller view table than exports use: it re-bakes on every edit.
  preview->renderer_->setViewTableSize(kPreviewViewTableWidth, kPreviewViewTableHeight, true);
  preview->renderer_->setCloudPanoramaWidth(kEditorCloudPanoramaWidth);
  if (!preview->renderer_->setStyle(style, previewTier(style), error)) return nullptr;
  preview->timer_ = std::make_unique<GpuTimer>();
  for (Canvas& canvas : preview->canvases_) {
    glGenFramebuffers(1, &canvas.fbo);
    glGenTextures(1, &canvas.texture);
  }
  return preview;
}

SkyPreview::~SkyPreview() {
  for (Canvas& canvas : canvases_) {
    if (canvas.fbo) glDeleteFramebuffers(1, &canvas.fbo);
    if (canvas.texture) glDeleteTextures(1, &canvas.texture);
  }
}

bool SkyPreview::setStyle(const Style& style, std::string* error) {
  return renderer_->setStyle(style, previewTier(style), error);
}

// Sizes the canvas for the full image of the view and clears it (the cross' empty cells).
void SkyPreview::prepare(Canvas& canvas, const ViewProjection& projection, double framebufferScale) {
  const ScreenRect& image = projection.imageRect();
  const int width = pixels(image.size.x * framebufferScale), height = pixels(image.size.y * framebufferScale);
  if (width > canvas.size.x || height > canvas.size.y) {
    canvas.size = {roundUp(std::max(width, canvas.size.x), kTextureGranularity),
                   roundUp(std::max(height, canvas.size.y), kTextureGranularity)};
    glBindTexture(GL_TEXTURE_2D, canvas.texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, canvas.size.x, canvas.size.y, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindFramebuffer(GL_FRAMEBUFFER, canvas.fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, canvas.texture, 0);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, canvas.fbo);
  glViewport(0, 0, canvas.size.x, canvas.size.y);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

glm::ivec2 SkyPreview::drawView(const ViewProjection& projection, double framebufferScale, double scale) {
  const ScreenRect& image = projection.imageRect();
  switch (projection.view()) {
    case PreviewView::Camera: {
      // The basis of the full-resolution view: a draft looks along the same directions.
      const int width = pixels(image.size.x * framebufferScale), height = pixels(image.size.y * framebufferScale);
      const glm::ivec2 size{pixels(width * scale), pixels(height * scale)};
      renderer_->draw(GpuProjection::View, cameraBasis(projection.cameraSettings(), width, height), 0.0, 0, 0, size.x,
                      size.y);
      return size;
    }
    case PreviewView::Dome: {
      const int side = pixels(image.size.x * framebufferScale * scale);
      renderer_->draw(GpuProjection::Dome, {}, 0.0, 0, 0, side, side);
      return {side, side};
    }
    case PreviewView::CubeCross: {
      const int cell = pixels(projection.crossCellSize() * framebufferScale * scale);
      for (int row = 0; row < 3; ++row)
        for (int column = 0; column < 4; ++column) {
          const int face = kCrossCells[row][column];
          if (face < 0) continue;
          // GL rows count from the bottom: the cross's top row is the texture's highest.
          renderer_->draw(GpuProjection::View, projection.crossFaceBasis(face), 0.0, column * cell, (2 - row) * cell,
                          cell, cell);
        }
      return {4 * cell, 3 * cell};
    }
  }
  return {0, 0};
}

bool SkyPreview::endTiming(int firstDrawsBefore, double pixels, PassCost cost) {
  if (renderer_->firstDraws() != firstDrawsBefore) {
    timer_->discard();
    return false;
  }
  timer_->end(pixels, cost);
  return true;
}

double SkyPreview::shadedPixels(const ViewProjection& projection, glm::ivec2 image, int rows) {
  const double area = double(image.x) * double(std::min(rows, image.y));
  return projection.view() == PreviewView::CubeCross ? 0.5 * area : area;
}

void SkyPreview::renderNow(const ViewProjection& projection, double framebufferScale, double scale, bool draft) {
  refinement_.reset();
  // Drafts march the clouds at the fast tier (half the steps: more grain, which a draft's
  // lower resolution hides) and so can be sharper within the same budget; from a complete
  // panorama nothing is marched.
  const bool fromPanorama = renderer_->cloudPanoramaComplete();
  lastRenderCheaperClouds_ =
      renderer_->setCloudTierOverride(draft && !fromPanorama ? std::optional(CloudTier::Fast) : std::nullopt);
  Canvas& canvas = front();
  const CanvasBinding binding(canvas.fbo);
  prepare(canvas, projection, framebufferScale);
  const int firstDraws = renderer_->firstDraws();
  timer_->begin();
  canvas.rendered = drawView(projection, framebufferScale, scale);
  lastRenderUntimed_ = !endTiming(firstDraws, shadedPixels(projection, canvas.rendered, canvas.rendered.y),
                                  fromPanorama ? PassCost::FromPanorama
                                  : lastRenderCheaperClouds_ ? PassCost::CheaperDraft
                                                             : PassCost::Full);
}

void SkyPreview::startRefinement(const ViewProjection& projection, double framebufferScale) {
  Canvas& canvas = back();
  const CanvasBinding binding(canvas.fbo);
  prepare(canvas, projection, framebufferScale);
  canvas.rendered = {0, 0};
  refinement_ = Refinement{projection, framebufferScale, 0};
}

bool SkyPreview::refineRows(int rows) {
  if (!refinement_) return false;
  renderer_->setCloudTierOverride(std::nullopt);  // the full image: the style's own tier
  Canvas& canvas = back();
  const CanvasBinding binding(canvas.fbo);
  // Each band draws the whole view; the scissor keeps the shading to the band's rows.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, refinement_->rowsDone, canvas.size.x, rows);
  const int firstDraws = renderer_->firstDraws();
  timer_->begin();
  const glm::ivec2 image = drawView(refinement_->projection, refinement_->framebufferScale, 1.0);
  const int bandRows = std::min(rows, image.y - refinement_->rowsDone);
  endTiming(firstDraws, shadedPixels(refinement_->projection, image, bandRows),
            renderer_->cloudPanoramaComplete() ? PassCost::FromPanorama : PassCost::Full);  // if not, the next band measures
  refinement_->rowsDone += rows;
  if (refinement_->rowsDone < image.y) return false;
  canvas.rendered = image;
  front_ = 1 - front_;
  refinement_.reset();
  return true;
}

int SkyPreview::fillPanorama(int rows) {
  if (!panoramaPending() || rows < 1) return 0;
  const int before = renderer_->cloudPanoramaRows();
  // The fill's program is drawn for the first time in its first band: that band's time is
  // the compiler's, and goes unmeasured.
  timer_->begin();
  const int firstDraws = renderer_->firstDraws();
  const int filled = renderer_->fillCloudPanorama(rows) - before;
  endTiming(firstDraws, double(filled) * double(renderer_->cloudPanoramaWidthInUse()), PassCost::PanoramaFill);
  return filled;
}

glm::dvec2 SkyPreview::uvTopLeft() const {
  const Canvas& c = front();
  if (c.size.y == 0) return {0.0, 0.0};
  return {0.0, double(c.rendered.y) / c.size.y};
}

glm::dvec2 SkyPreview::uvBottomRight() const {
  const Canvas& c = front();
  if (c.size.x == 0) return {0.0, 0.0};
  return {double(c.rendered.x) / c.size.x, 0.0};
}

}  // namespace sky::editor

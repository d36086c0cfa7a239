// The editor's preview image: the shared GPU renderer (sky::GpuSkyRenderer in the window's GL
// context) drawing one view (camera, dome fisheye, or the cube cross an export writes) into
// an offscreen texture the preview window shows. A whole image is drawn at once, at full or
// reduced resolution (a draft fills the texture's lower-left part and is stretched on
// screen); or the full-resolution image is drawn in bands of rows into a second texture,
// frame after frame, and shown once complete.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "editor/gpu_timer.h"
#include "editor/picking.h"
#include "sky_export/gpu_renderer.h"

namespace sky::editor {

class SkyPreview {
 public:
  // In the GL context current on this thread; nullptr with *error when the shader fails.
  static std::unique_ptr<SkyPreview> create(const Style& style, std::string* error);
  ~SkyPreview();
  SkyPreview(const SkyPreview&) = delete;
  SkyPreview& operator=(const SkyPreview&) = delete;

  // The renderer follows the style (the shader is rebuilt only when its features change).
  bool setStyle(const Style& style, std::string* error);

  // Draws the view laid out by `projection` (screen pixels) at `scale` of its full resolution
  // and shows it (framebufferScale framebuffer pixels per screen pixel). Stops a refinement. A
  // draft marches a cloud layer at the fast tier; the full image at the style's.
  void renderNow(const ViewProjection& projection, double framebufferScale, double scale, bool draft = false);
  // Starts the full-resolution image of this view behind the one shown.
  void startRefinement(const ViewProjection& projection, double framebufferScale);
  bool refining() const { return refinement_.has_value(); }
  // Draws the refinement's next `rows` rows; true when the image is complete (and now shown).
  bool refineRows(int rows);

  unsigned texture() const { return front().texture; }
  // The texture coordinates of the shown image's top-left and bottom-right corners.
  glm::dvec2 uvTopLeft() const;
  glm::dvec2 uvBottomRight() const;
  glm::ivec2 shownSize() const { return front().rendered; }

  std::optional<TimedPass> pollTiming() { return timer_->poll(); }
  // Whether the last renderNow went untimed: it drew a shader for the first time
  // (GpuSkyRenderer::firstDraws), so its time was mostly the compiler's.
  bool lastRenderUntimed() const { return lastRenderUntimed_; }
  const std::string& timingSource() const { return timer_->source(); }
  std::string description() const { return renderer_->description(); }
  // Whether the last renderNow marched the clouds at a cheaper tier than the style's.
  bool lastRenderCheaperClouds() const { return lastRenderCheaperClouds_; }

  // The cloud panorama (GpuSkyRenderer::setCloudPanoramaWidth, kEditorCloudPanoramaWidth texels
  // wide) of a style with a cloud layer: emptied by each edit of the sky, filled here a band of
  // rows at a time (timed as PassCost::PanoramaFill) and, once complete, read by every view.
  bool panoramaPending() const { return renderer_->cloudPanoramaWidthInUse() > 0 && !renderer_->cloudPanoramaComplete(); }
  bool panoramaComplete() const { return renderer_->cloudPanoramaComplete(); }
  int panoramaWidth() const { return renderer_->cloudPanoramaWidthInUse(); }
  int panoramaHeight() const { return renderer_->cloudPanoramaHeight(); }
  int panoramaRowsFilled() const { return renderer_->cloudPanoramaRows(); }
  // Fills the next `rows` rows; returns the rows filled by this call.
  int fillPanorama(int rows);

 private:
  struct Canvas {
    unsigned fbo = 0;
    unsigned texture = 0;
    glm::ivec2 size{0, 0};      // allocated
    glm::ivec2 rendered{0, 0};  // the image in its lower-left corner
  };
  struct Refinement {
    ViewProjection projection;
    double framebufferScale;
    int rowsDone;
  };
  SkyPreview() = default;
  const Canvas& front() const { return canvases_[size_t(front_)]; }
  Canvas& front() { return canvases_[size_t(front_)]; }
  Canvas& back() { return canvases_[size_t(1 - front_)]; }
  void prepare(Canvas& canvas, const ViewProjection& projection, double framebufferScale);
  // Draws the view into the bound canvas; returns the size of the image it makes.
  glm::ivec2 drawView(const ViewProjection& projection, double framebufferScale, double scale);
  // The pixels a pass over `rows` rows of this image shades (the cross covers half its cells).
  static double shadedPixels(const ViewProjection& projection, glm::ivec2 image, int rows);
  // Ends the timed pass begun when the renderer's firstDraws() was `firstDrawsBefore`: measured,
  // or dropped when it drew a shader for the first time (its time was the compiler's). True
  // when measured.
  bool endTiming(int firstDrawsBefore, double pixels, PassCost cost = PassCost::Full);

  std::unique_ptr<GpuSkyRenderer> renderer_;
  std::unique_ptr<GpuTimer> timer_;
  std::array<Canvas, 2> canvases_{};
  int front_ = 0;
  std::optional<Refinement> refinement_;
  bool lastRenderUntimed_ = false;
  bool lastRenderCheaperClouds_ = false;
};

}  // namespace sky::editor

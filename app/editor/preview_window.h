// The preview window: tabs for the camera, dome and cube-cross views, a tool bar, the sky
// image with its overlay (horizon, compass, the sun, cloud-shape handles) and the mouse
// input that edits the document through it (place the sun, add, drag and delete control
// points) or moves the camera (drag to look around, wheel to zoom). It also decides, through
// PreviewSchedule, when the image is re-rendered and at what resolution.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <imgui.h>

#include "editor/document.h"
#include "editor/editor_state.h"
#include "editor/picking.h"
#include "editor/preview_schedule.h"
#include "editor/sky_preview.h"

namespace sky::editor {

// What the preview measured, for the readouts.
struct PreviewStats {
  std::optional<double> fullPassMs;  // a full-resolution sky pass, from the measured cost per pixel
  glm::ivec2 fullSize{0, 0};         // the full image's size in pixels
  double shownScale = 1.0;           // of the image on screen now
  std::string timingSource;          // how the passes are timed (gpu_timer.h)
  int panoramaRows = 0;              // the cloud panorama's rows filled, of panoramaHeight (0: none)
  int panoramaHeight = 0;
};

class PreviewWindow {
 public:
  // preview may be null (no GPU renderer): the window then shows rendererError.
  void draw(StyleDocument& document, ViewState& view, EditingTools& tools, SkyPreview* preview,
            const std::string& rendererError, double now);
  // Something is being dragged or the view just moved: the preview drafts.
  bool interacting(const StyleDocument& document, double now) const;
  const PreviewStats& stats() const { return stats_; }
  // The texture is current and nothing is pending (the app may sleep until the next event).
  bool settled() const { return settled_; }

 private:
  void drawViewTabs(ViewState& view);
  void drawToolBar(ViewState& view, EditingTools& tools);
  // The sky image's invisible button, as it stood right after it was submitted.
  struct SkyItemState {
    bool hovered = false;
    bool activated = false;
    bool active = false;
  };
  void handleMouse(const SkyItemState& item, const ViewProjection& projection, StyleDocument& document, ViewState& view,
                   EditingTools& tools, double now);
  void handleKeys(StyleDocument& document, EditingTools& tools);
  void addPointAt(const SkyPoint& point, StyleDocument& document, EditingTools& tools);
  void deleteHandle(const HandleRef& handle, StyleDocument& document, EditingTools& tools);
  void refreshImage(const ViewProjection& projection, const StyleDocument& document, const ViewState& view,
                    SkyPreview& preview, double now);
  void collectTimings(SkyPreview& preview);
  void drawOverlay(ImDrawList* drawList, const ViewProjection& projection, const Style& style,
                   const EditingTools& tools, const std::optional<HandleRef>& hovered) const;
  void drawStatusLine() const;

  PreviewSchedule schedule_;
  PreviewStats stats_;
  std::optional<PreviewView> tabShown_;
  std::optional<PreviewKey> refining_;  // the image being refined in bands
  std::optional<HandleRef> dragged_;
  bool lookingAround_ = false;
  double lastCameraMove_ = -1e300;
  std::uint64_t rendererRevision_ = 0;
  std::string styleError_;
  bool settled_ = false;
};

}  // namespace sky::editor

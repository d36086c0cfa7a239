// When the preview re-renders, and how: nothing while its inputs stand still (the texture
// already shows them); a reduced-resolution draft, sized to a time budget, while the artist
// drags a control or the view; and once the interaction stops, the full resolution, in one
// go when that fits the budget, else in bands of rows over the next frames (the draft stays
// on screen until the full image is complete), so the UI never waits on a slow GPU. A style
// with a cloud layer then fills its cloud panorama in bands, in the frames the view leaves
// free; once it is complete, a new view reads the layer from it, at about the clear sky's cost.
#pragma once

#include <cstdint>
#include <optional>

#include "editor/gpu_timer.h"
#include "editor/picking.h"
#include "sky_core/camera.h"

namespace sky::editor {

// Everything the preview image depends on.
struct PreviewKey {
  std::uint64_t styleRevision = 0;
  PreviewView view = PreviewView::Camera;
  Camera camera;
  int width = 0;  // the view's size in framebuffer pixels
  int height = 0;
};
bool operator==(const PreviewKey& a, const PreviewKey& b);

// The part of a view's image the sky pass shades: the cube cross fills 6 of its 12 cells.
double shadedFraction(PreviewView view);

struct PreviewWork {
  std::optional<double> renderScale;  // render the whole image now, at this scale (1 = full)
  bool refine = false;                // continue the full-resolution image in bands
  bool draft = false;                 // the whole image is a draft: the clouds may march cheaper
};

class PreviewSchedule {
 public:
  static constexpr double kMinDraftScale = 0.15;
  explicit PreviewSchedule(double frameBudgetMs = 25.0) : budgetMs_(frameBudgetMs) {}

  PreviewWork work(const PreviewKey& key, bool interacting) const;
  // A whole image was rendered at `scale`.
  void rendered(const PreviewKey& key, double scale);
  // The banded full-resolution image of `key` is complete and shown.
  void refined(const PreviewKey& key) { rendered(key, 1.0); }
  // The last whole image went unmeasured (its pass compiled a shader): with no cost measured
  // yet, the shown image is rendered once more, in full, to measure it.
  void unmeasured();
  // A measured pass: its time and the pixels it shaded. Kept as a smoothed cost per pixel for
  // each kind of view pass (full, cheaper drafts, from the panorama); a panorama band's as
  // measured last (the bands' cost changes from row to row: the nadir's rows march nothing).
  void measured(double milliseconds, double pixels, PassCost cost = PassCost::Full);
  // Whether the renderer now draws the views from a complete cloud panorama: their cost is then
  // the panorama's own, and drafts are no cheaper than the full image.
  void setFromPanorama(bool fromPanorama) { fromPanorama_ = fromPanorama; }
  bool fromPanorama() const { return fromPanorama_; }
  // How many rows of a panorama `width` texels wide the next band fills within the budget: at
  // most twice the last band (the cost grows towards the horizon), kFirstPanoramaRows unmeasured.
  static constexpr int kFirstPanoramaRows = 4;
  int panoramaRows(int width) const;
  // A band of `rows` rows was filled (its time arrives through measured()).
  void panoramaFilled(int rows) { lastPanoramaRows_ = rows; }
  // With only cheaper drafts measured, a full pass is estimated at this many times their cost
  // per pixel: the fast cloud tier costs 0.43-0.72 of the others per direction (aoas bench
  // --cloud-tiers-only), so 2.5 errs towards bands, never towards a frame over the budget.
  static constexpr double kFullOverCheaperDraft = 2.5;

  // The budget over the estimated draft cost, as a scale of width and height.
  double draftScale(const PreviewKey& key) const;
  // How many rows of a full-resolution band fit the budget.
  int refinementRows(const PreviewKey& key) const;
  // A full-resolution pass of this size, from the measured cost per pixel.
  std::optional<double> estimatedFullMs(const PreviewKey& key) const;
  double shownScale() const { return shownScale_; }

 private:
  double fullMsPerPixel() const;  // measured, or estimated from cheaper drafts; < 0: unknown
  double budgetMs_;
  std::optional<PreviewKey> shown_;
  double shownScale_ = 0.0;
  double msPerPixel_ = -1.0;       // full passes (and drafts at the style's own cost)
  double draftMsPerPixel_ = -1.0;  // drafts at a cheaper cloud tier
  double panoramaViewMsPerPixel_ = -1.0;  // views read from a complete cloud panorama
  double panoramaFillMsPerTexel_ = -1.0;  // the last band of the panorama's fill
  int lastPanoramaRows_ = 0;
  bool fromPanorama_ = false;
  bool remeasure_ = false;  // unmeasured() with no cost known: render the shown image again
};

}  // namespace sky::editor

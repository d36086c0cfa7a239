#include "editor/preview_schedule.h"

#include <algorithm>
#include <cmath>

namespace sky::editor {
namespace {

constexpr int kMinBandRows = 8;  // fewer rows per band cost more in draw calls than they save

}  // namespace

bool operator==(const PreviewKey& a, const PreviewKey& b) {
  return a.styleRevision == b.styleRevision && a.view == b.view && a.width == b.width && a.height == b.height &&
         (a.view != PreviewView::Camera ||
          (a.camera.yawDeg == b.camera.yawDeg && a.camera.pitchDeg == b.camera.pitchDeg &&
           a.camera.fovYDeg == b.camera.fovYDeg));
}

double shadedFraction(PreviewView view) { return view == PreviewView::CubeCross ? 0.5 : 1.0; }

PreviewWork PreviewSchedule::work(const PreviewKey& key, bool interacting) const {
  if (key.width < 1 || key.height < 1) return {};
  const bool stale = !shown_ || !(*shown_ == key);
  const auto full = estimatedFullMs(key);
  const bool fits = full && *full <= budgetMs_;
  const bool cheaperDraft = !fits && !fromPanorama_;  // from the panorama, no tier marches cheaper
  if (interacting) return stale ? PreviewWork{draftScale(key), false, cheaperDraft} : PreviewWork{};
  if (!stale && shownScale_ >= 1.0 && !remeasure_) return {};
  // An unknown cost is measured by rendering once in full.
  if (!full || fits) return {1.0, false, false};
  return {stale ? std::optional<double>(draftScale(key)) : std::nullopt, true, stale && cheaperDraft};
}

void PreviewSchedule::rendered(const PreviewKey& key, double scale) {
  shown_ = key;
  shownScale_ = scale;
  remeasure_ = false;
}

void PreviewSchedule::unmeasured() { remeasure_ = fullMsPerPixel() < 0.0 && draftMsPerPixel_ < 0.0; }

void PreviewSchedule::measured(double milliseconds, double pixels, PassCost kind) {
  if (!(milliseconds > 0.0) || !(pixels >= 1.0)) return;
  const double sample = milliseconds / pixels;
  if (kind == PassCost::PanoramaFill) {
    panoramaFillMsPerTexel_ = sample;
    return;
  }
  // Smoothed so that one slow frame (the OS, another process) does not halve the draft (a
  // shader's first draw is not measured at all: SkyPreview drops it).
  double& cost = kind == PassCost::CheaperDraft ? draftMsPerPixel_
                 : kind == PassCost::FromPanorama ? panoramaViewMsPerPixel_
                                                  : msPerPixel_;
  cost = cost < 0.0 ? sample : 0.7 * cost + 0.3 * sample;
}

int PreviewSchedule::panoramaRows(int width) const {
  if (panoramaFillMsPerTexel_ < 0.0 || width < 1 || lastPanoramaRows_ < 1) return kFirstPanoramaRows;
  const double rows = budgetMs_ / (panoramaFillMsPerTexel_ * double(width));
  return std::clamp(int(std::floor(rows)), 1, 2 * lastPanoramaRows_);
}

double PreviewSchedule::fullMsPerPixel() const {
  if (fromPanorama_) return panoramaViewMsPerPixel_;
  if (msPerPixel_ >= 0.0) return msPerPixel_;
  return draftMsPerPixel_ >= 0.0 ? draftMsPerPixel_ * kFullOverCheaperDraft : -1.0;
}

std::optional<double> PreviewSchedule::estimatedFullMs(const PreviewKey& key) const {
  const double cost = fullMsPerPixel();
  if (cost < 0.0) return std::nullopt;
  return cost * double(key.width) * double(key.height) * shadedFraction(key.view);
}

double PreviewSchedule::draftScale(const PreviewKey& key) const {
  const auto full = estimatedFullMs(key);
  if (!full) return 0.5;
  if (*full <= budgetMs_) return 1.0;
  // A cheaper draft's own cost where it has been measured, else the full pass's.
  const double draft = draftMsPerPixel_ >= 0.0 && !fromPanorama_
                           ? draftMsPerPixel_ * double(key.width) * double(key.height) * shadedFraction(key.view)
                           : *full;
  return std::clamp(std::sqrt(budgetMs_ / draft), kMinDraftScale, 1.0);
}

int PreviewSchedule::refinementRows(const PreviewKey& key) const {
  const double cost = fullMsPerPixel();
  if (cost < 0.0 || key.width < 1) return std::max(key.height, 1);
  const double rows = budgetMs_ / (cost * double(key.width) * shadedFraction(key.view));
  return std::clamp(int(std::lround(rows)), std::min(kMinBandRows, std::max(key.height, 1)), std::max(key.height, 1));
}

}  // namespace sky::editor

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
  if (interacting) return stale ? PreviewWork{draftScale(key), false} : PreviewWork{};
  if (!stale && shownScale_ >= 1.0 && !remeasure_) return {};
  // An unknown cost is measured by rendering once in full.
  const auto full = estimatedFullMs(key);
  if (!full || *full <= budgetMs_) return {1.0, false};
  return {stale ? std::optional<double>(draftScale(key)) : std::nullopt, true};
}

void PreviewSchedule::rendered(const PreviewKey& key, double scale) {
  shown_ = key;
  shownScale_ = scale;
  remeasure_ = false;
}

void PreviewSchedule::unmeasured() { remeasure_ = msPerPixel_ < 0.0; }

void PreviewSchedule::measured(double milliseconds, double pixels) {
  if (!(milliseconds > 0.0) || !(pixels >= 1.0)) return;
  const double sample = milliseconds / pixels;
  // Smoothed so that one slow frame (the OS, another process) does not halve the draft (a
  // shader's first draw is not measured at all: SkyPreview drops it).
  msPerPixel_ = msPerPixel_ < 0.0 ? sample : 0.7 * msPerPixel_ + 0.3 * sample;
}

std::optional<double> PreviewSchedule::estimatedFullMs(const PreviewKey& key) const {
  if (msPerPixel_ < 0.0) return std::nullopt;
  return msPerPixel_ * double(key.width) * double(key.height) * shadedFraction(key.view);
}

double PreviewSchedule::draftScale(const PreviewKey& key) const {
  const auto full = estimatedFullMs(key);
  if (!full) return 0.5;
  if (*full <= budgetMs_) return 1.0;
  return std::clamp(std::sqrt(budgetMs_ / *full), kMinDraftScale, 1.0);
}

int PreviewSchedule::refinementRows(const PreviewKey& key) const {
  if (msPerPixel_ < 0.0 || key.width < 1) return std::max(key.height, 1);
  const double rows = budgetMs_ / (msPerPixel_ * double(key.width) * shadedFraction(key.view));
  return std::clamp(int(std::lround(rows)), std::min(kMinBandRows, std::max(key.height, 1)), std::max(key.height, 1));
}

}  // namespace sky::editor

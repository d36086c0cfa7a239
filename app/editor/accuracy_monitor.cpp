#include "editor/accuracy_monitor.h"

#include <chrono>

#include "sky_core/evaluator.h"
#include "sky_core/sky_params.h"

namespace sky::editor {
namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Enough repeats of a fast tier over the set for the clock to resolve the time.
constexpr int kTimingRepeats = 8;

}  // namespace

AccuracyReport measureAccuracy(const Style& style, std::uint64_t styleRevision, int directions) {
  AccuracyReport report;
  report.styleRevision = styleRevision;
  const std::vector<glm::dvec3> set = skyDirections(directions);
  report.directions = int(set.size());
  // The tiers are measured with the clouds at the cloud tier they are drawn at.
  report.cloudAutoChoice = chooseAutoCloudTier(style);
  Style drawn = style;
  if (drawn.render.cloudTier == CloudTier::Auto) drawn.render.cloudTier = report.cloudAutoChoice.tier;
  const SkyEvaluator reference(drawn, ModelTier::Reference);
  auto start = Clock::now();
  const std::vector<glm::dvec3> truth = evaluateAll(reference, set, 1);
  report.referenceMillisecondsPerDirection = millisecondsSince(start) / std::max<std::size_t>(set.size(), 1);
  const glm::dvec3 sun = reference.params().sunDirection;
  const double sunRadius = reference.params().sunAngularRadius;
  report.autoChoice = chooseAutoTier(drawn);
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Lut, ModelTier::Integrated}) {
    const SkyEvaluator sky(drawn, tier);
    start = Clock::now();
    std::vector<glm::dvec3> approx;
    for (int i = 0; i < kTimingRepeats; ++i) approx = evaluateAll(sky, set, 1);
    const double ms = millisecondsSince(start) / kTimingRepeats;
    report.tiers.push_back(
        {tier, relativeErrors(approx, truth, set, sun, sunRadius), 1000.0 * ms / std::max<std::size_t>(set.size(), 1)});
  }
  return report;
}

AccuracyMonitor::AccuracyMonitor(int directions) : directions_(directions), worker_([this] { work(); }) {}

AccuracyMonitor::~AccuracyMonitor() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    pending_.reset();
  }
  wake_.notify_all();
  worker_.join();
}

void AccuracyMonitor::request(const Style& style, std::uint64_t styleRevision) {
  {
    std::lock_guard lock(mutex_);
    pending_ = Request{style, styleRevision};
  }
  wake_.notify_all();
}

std::optional<AccuracyReport> AccuracyMonitor::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

bool AccuracyMonitor::busy() const {
  std::lock_guard lock(mutex_);
  return measuring_ || pending_.has_value();
}

void AccuracyMonitor::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || pending_.has_value(); });
    if (stopping_) return;
    Request request = std::move(*pending_);
    pending_.reset();
    measuring_ = true;
    lock.unlock();
    AccuracyReport report = measureAccuracy(request.style, request.revision, directions_);
    lock.lock();
    measuring_ = false;
    latest_ = std::move(report);
  }
}

}  // namespace sky::editor

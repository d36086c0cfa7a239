// The Render panel's accuracy readout: each GPU tier's error against the double-precision
// reference for the current style (sky::relativeErrors on a small Fibonacci set of sky
// directions) and its CPU cost per direction, computed on a background thread so the UI never
// waits; a newer request replaces one not yet started, and a result for an older style is
// still shown until the newer one arrives.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "sky_core/accuracy.h"
#include "sky_core/auto_tier.h"
#include "sky_core/style.h"

namespace sky::editor {

struct TierAccuracy {
  ModelTier tier = ModelTier::ONeil;
  ErrorStats error;  // against the reference, sun disk excluded
  double cpuMicrosecondsPerDirection = 0.0;
};

struct AccuracyReport {
  std::uint64_t styleRevision = 0;
  int directions = 0;
  std::vector<TierAccuracy> tiers;  // oneil, lut, integrated
  AutoChoice autoChoice;            // what "auto" picks for this style (shown when the style uses it)
  CloudAutoChoice cloudAutoChoice;  // and for its cloud tier
  double referenceMillisecondsPerDirection = 0.0;
};

// Computes the report for one style on the calling thread (one thread of work).
AccuracyReport measureAccuracy(const Style& style, std::uint64_t styleRevision, int directions);

class AccuracyMonitor {
 public:
  static constexpr int kDefaultDirections = 48;
  explicit AccuracyMonitor(int directions = kDefaultDirections);
  ~AccuracyMonitor();
  AccuracyMonitor(const AccuracyMonitor&) = delete;
  AccuracyMonitor& operator=(const AccuracyMonitor&) = delete;

  // Measures this style next (replacing a request that has not started).
  void request(const Style& style, std::uint64_t styleRevision);
  // The newest finished report.
  std::optional<AccuracyReport> latest() const;
  // A request is waiting or being measured.
  bool busy() const;

 private:
  struct Request {
    Style style;
    std::uint64_t revision;
  };
  void work();

  const int directions_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Request> pending_;
  std::optional<AccuracyReport> latest_;
  bool measuring_ = false;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace sky::editor

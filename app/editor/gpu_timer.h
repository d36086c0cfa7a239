// Timing the preview's sky pass: GL_TIME_ELAPSED queries read back a frame or more later (so
// the GPU never stalls the UI), or, where timer queries are missing or do not time the work,
// the CPU clock around the draws with a glFinish (exact, at the cost of a wait). Mesa's
// software rasterisers (llvmpipe, softpipe) are the second case: their queries time the
// recording of the commands, which their own threads execute later.
#pragma once

#include <array>
#include <chrono>
#include <deque>
#include <optional>
#include <string>

namespace sky::editor {

// What a timed pass did, so that each kind of pass is costed apart.
enum class PassCost {
  Full,            // the view at the style's own cost
  CheaperDraft,    // a draft that marched the clouds at a cheaper tier than the style's
  FromPanorama,    // the view with its cloud layer read from a complete cloud panorama (no march)
  PanoramaFill,    // a band of the cloud panorama filled (its pixels: the band's texels)
};

struct TimedPass {
  double milliseconds = 0.0;
  double pixels = 0.0;  // what the pass shaded, for a cost per pixel
  PassCost cost = PassCost::Full;
};

class GpuTimer {
 public:
  GpuTimer();  // in the GL context it will time
  ~GpuTimer();
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;

  bool usesTimerQueries() const { return queriesSupported_; }
  // "GPU timer query" or "CPU clock (...why...)", for the readouts.
  const std::string& source() const { return source_; }
  // Around one pass; passes do not nest.
  void begin();
  void end(double pixels, PassCost cost = PassCost::Full);
  // Ends the pass without a measurement (it did work that later passes will not: a shader's
  // first draw, which a software rasteriser spends compiling it).
  void discard();
  // The oldest finished measurement, if any.
  std::optional<TimedPass> poll();

 private:
  struct Pending {
    unsigned query;
    TimedPass pass;
  };
  static constexpr int kQueries = 4;
  bool queriesSupported_ = false;
  std::string source_;
  std::array<unsigned, kQueries> queries_{};
  int nextQuery_ = 0;
  bool queryOpen_ = false;
  std::deque<Pending> pending_;
  std::deque<TimedPass> finished_;
  std::chrono::steady_clock::time_point cpuStart_;
};

}  // namespace sky::editor

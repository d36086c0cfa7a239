#include "editor/gpu_timer.h"

#include <epoxy/gl.h>

#include <cstring>

namespace sky::editor {

namespace {

bool softwareRasteriser() {
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return renderer && (std::strstr(renderer, "llvmpipe") || std::strstr(renderer, "softpipe"));
}

}  // namespace

GpuTimer::GpuTimer() {
  queriesSupported_ = epoxy_gl_version() >= 33 || epoxy_has_gl_extension("GL_ARB_timer_query");
  if (queriesSupported_) {
    GLint bits = 0;
    glGetQueryiv(GL_TIME_ELAPSED, GL_QUERY_COUNTER_BITS, &bits);
    queriesSupported_ = bits > 0;
  }
  if (!queriesSupported_) {
    source_ = "CPU clock: no GL timer queries";
  } else if (softwareRasteriser()) {
    queriesSupported_ = false;
    source_ = "CPU clock: software GL";
  } else {
    source_ = "GPU timer query";
  }
  if (queriesSupported_) glGenQueries(kQueries, queries_.data());
}

GpuTimer::~GpuTimer() {
  if (queriesSupported_) glDeleteQueries(kQueries, queries_.data());
}

void GpuTimer::begin() {
  queryOpen_ = queriesSupported_ && int(pending_.size()) < kQueries;
  if (queryOpen_) {
    glBeginQuery(GL_TIME_ELAPSED, queries_[size_t(nextQuery_)]);
    return;
  }
  if (!queriesSupported_) cpuStart_ = std::chrono::steady_clock::now();
}

void GpuTimer::end(double pixels, PassCost cost) {
  const TimedPass pass{0.0, pixels, cost};
  if (queryOpen_) {
    glEndQuery(GL_TIME_ELAPSED);
    pending_.push_back({queries_[size_t(nextQuery_)], pass});
    nextQuery_ = (nextQuery_ + 1) % kQueries;
    queryOpen_ = false;
    return;
  }
  if (queriesSupported_) return;  // every query still in flight: this pass goes untimed
  glFinish();
  TimedPass timed = pass;
  timed.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cpuStart_).count();
  finished_.push_back(timed);
}

void GpuTimer::discard() {
  if (queryOpen_) {
    glEndQuery(GL_TIME_ELAPSED);  // its result is never read; the query is reused next
    queryOpen_ = false;
  }
}

std::optional<TimedPass> GpuTimer::poll() {
  while (!pending_.empty()) {
    GLint available = 0;
    glGetQueryObjectiv(pending_.front().query, GL_QUERY_RESULT_AVAILABLE, &available);
    if (!available) break;
    GLuint64 nanoseconds = 0;
    glGetQueryObjectui64v(pending_.front().query, GL_QUERY_RESULT, &nanoseconds);
    TimedPass pass = pending_.front().pass;
    pass.milliseconds = double(nanoseconds) * 1e-6;
    finished_.push_back(pass);
    pending_.pop_front();
  }
  if (finished_.empty()) return std::nullopt;
  TimedPass pass = finished_.front();
  finished_.pop_front();
  return pass;
}

}  // namespace sky::editor

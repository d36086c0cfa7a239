#include "editor/export_job.h"

namespace sky::editor {

ExportJob::~ExportJob() {
  cancel();
  wait();
}

bool ExportJob::start(const Style& style, const ExportOptions& options) {
  if (running()) return false;
  wait();  // join the previous, finished worker
  {
    std::lock_guard lock(mutex_);
    running_ = true;
    result_.reset();
    progress_ = {0.0, "starting"};
  }
  options_ = options;
  cancel_ = false;
  worker_ = std::thread([this, style, options] {
    ExportResult r = exportSky(
        style, options,
        [this](const ExportProgress& p) {
          std::lock_guard lock(mutex_);
          progress_ = p;
        },
        &cancel_);
    std::lock_guard lock(mutex_);
    result_ = std::move(r);
    running_ = false;
  });
  return true;
}

bool ExportJob::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

ExportProgress ExportJob::progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

std::optional<ExportResult> ExportJob::result() const {
  std::lock_guard lock(mutex_);
  return result_;
}

void ExportJob::wait() {
  if (worker_.joinable()) worker_.join();
}

}  // namespace sky::editor

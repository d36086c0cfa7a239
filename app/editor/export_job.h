// An export running beside the UI: sky::exportSky on a worker thread (the GPU backend makes
// its own headless EGL context there), with its progress readable at any time and a cancel
// that the exporter polls between stages (a cancelled export removes what it wrote).
#pragma once

#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

#include "sky_export/exporter.h"

namespace sky::editor {

// The export dialog's words for the options an export error names: its controls' labels.
inline constexpr const char* kOverwriteFilesLabel = "overwrite files";
inline const ExportOptionWords kEditorExportWords{"layout", "size",
                                                  std::string("tick \"") + kOverwriteFilesLabel + "\" to replace it"};

class ExportJob {
 public:
  ExportJob() = default;
  ~ExportJob();  // cancels a running export and waits for it
  ExportJob(const ExportJob&) = delete;
  ExportJob& operator=(const ExportJob&) = delete;

  // Starts an export; false when one is still running.
  bool start(const Style& style, const ExportOptions& options);
  bool running() const;
  ExportProgress progress() const;
  // Set once the export has finished (successfully, with an error, or cancelled).
  std::optional<ExportResult> result() const;
  const ExportOptions& options() const { return options_; }
  void cancel() { cancel_ = true; }
  // Blocks until the worker is done (tests, shutdown).
  void wait();

 private:
  ExportOptions options_;
  mutable std::mutex mutex_;
  ExportProgress progress_;
  std::optional<ExportResult> result_;
  bool running_ = false;
  std::atomic<bool> cancel_{false};
  std::thread worker_;
};

}  // namespace sky::editor

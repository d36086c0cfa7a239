// Crash recovery: while a document has unsaved changes, the editor keeps a copy of it in a
// recovery file (a few seconds behind at most); a clean quit, or saving, removes the file,
// so finding one at start means the last session ended without either and its changes can be
// offered back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "editor/document.h"

namespace sky::editor {

inline constexpr const char* kRecoveryFormatName = "aoas-recovery";

// {"format": "aoas-recovery", "version": 1, "documentPath": ..., "style": {the style file's
// object}}, written atomically (a temporary file beside it, then a rename). "" on success.
std::string writeRecoveryFile(const std::string& file, const StyleDocument& document);

struct RecoveredSession {
  Style style;
  std::string documentPath;  // "" for an untitled document
};
struct RecoveryReadResult {
  std::optional<RecoveredSession> session;  // none: no file, or the error below
  std::string error;                        // the file exists but cannot be used
};
RecoveryReadResult readRecoveryFile(const std::string& file);

// Removes the file if it exists; "" on success or when there was none.
std::string removeRecoveryFile(const std::string& file);

// When to write or remove the recovery file, given the clock (seconds) and the document.
enum class RecoveryAction { None, Write, Remove };
class AutosaveSchedule {
 public:
  explicit AutosaveSchedule(double intervalSeconds = 3.0) : interval_(intervalSeconds) {}
  // Write: unsaved changes the file lacks, and the last write is `interval` old. Remove: the
  // document is clean (saved, or undone back to the saved state) and a file was written.
  RecoveryAction next(double now, std::uint64_t revision, bool dirty) const;
  void written(double now, std::uint64_t revision);
  void removed();
  bool fileWritten() const { return fileWritten_; }

 private:
  double interval_;
  double lastWrite_ = -1e300;
  std::uint64_t writtenRevision_ = 0;
  bool fileWritten_ = false;
};

}  // namespace sky::editor

// Crash recovery: while a document has unsaved changes, the editor keeps a copy of it in a
// recovery file (a few seconds behind at most); a clean quit, or saving, removes the file,
// so finding one at start means a session ended without either and its changes can be
// offered back. Each editor process has a file of its own, recovery-<pid>.json in the config
// folder, and holds an advisory lock (flock) on its companion recovery-<pid>.lock while it
// runs: two editors open at once never write or remove each other's file, and a file whose
// lock is free belongs to an editor that is gone. Earlier versions kept one recovery.json;
// it is found and offered the same way.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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
// The same from the file's text (`file` names it in messages): the fuzzer's entry.
RecoveryReadResult parseRecoveryText(std::string_view text, const std::string& file);

// Removes the file if it exists; "" on success or when there was none.
std::string removeRecoveryFile(const std::string& file);

// The lock on a recovery file (its companion NAME.lock), held while this object lives.
class RecoveryFileLock {
 public:
  RecoveryFileLock() = default;
  // Without waiting: an unlocked object when another editor holds the lock (or another
  // RecoveryFileLock of this process does), and *error too when the lock file cannot be made.
  static RecoveryFileLock tryLock(const std::string& recoveryFile, std::string* error);
  ~RecoveryFileLock();
  RecoveryFileLock(RecoveryFileLock&& other) noexcept;
  RecoveryFileLock& operator=(RecoveryFileLock&& other) noexcept;
  RecoveryFileLock(const RecoveryFileLock&) = delete;
  RecoveryFileLock& operator=(const RecoveryFileLock&) = delete;

  bool locked() const { return fd_ >= 0; }
  const std::string& recoveryFile() const { return file_; }
  // Removes the recovery file, then the lock file, and lets the lock go. "" or the error.
  std::string removeFiles();

 private:
  int fd_ = -1;
  std::string file_;
};
std::string recoveryLockFile(const std::string& recoveryFile);  // NAME.json -> NAME.lock

// This process's own recovery file in `folder`, locked: recovery-<pid>.json, or
// recovery-<pid>-<n>.json when that name is taken (a crashed editor that had the same process
// id left it, to be offered). Unlocked, with *error, when the folder cannot hold a lock file.
RecoveryFileLock claimRecoveryFile(const std::string& folder, std::string* error);

// The recovery files in `folder` that no running editor holds (recovery-*.json and the
// legacy recovery.json), locked for this process so that no other editor offers them too,
// newest first. *warnings gets a line for each one that could not be checked.
std::vector<RecoveryFileLock> findOrphanedRecoveryFiles(const std::string& folder,
                                                        std::vector<std::string>* warnings);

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

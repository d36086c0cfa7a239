#include "editor/recovery.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sky_core/staged_write.h"
#include "sky_core/style_json.h"

namespace sky::editor {
namespace fs = std::filesystem;
namespace {

constexpr int kMaxOwnNameTries = 100;

bool isRecoveryFileName(const std::string& name) {
  return name == "recovery.json" || (name.starts_with("recovery-") && name.ends_with(".json"));
}

}  // namespace

std::string writeRecoveryFile(const std::string& file, const StyleDocument& document) {
  nlohmann::ordered_json recovery;
  recovery["format"] = kRecoveryFormatName;
  recovery["version"] = 1;
  // Absolute, so that a later session started from another folder still finds the file.
  std::error_code ec;
  const fs::path absolute = document.untitled() ? fs::path() : fs::absolute(document.path(), ec);
  recovery["documentPath"] = ec ? document.path() : absolute.lexically_normal().string();
  recovery["style"] = styleToJson(document.style());
  const std::string reason = writeFileStaged(file, recovery.dump(2) + "\n");
  return reason.empty() ? "" : "cannot write the recovery file " + file + ": " + reason;
}

RecoveryReadResult readRecoveryFile(const std::string& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return {};
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) return {std::nullopt, "cannot read the recovery file " + file};
  return parseRecoveryText(text.str(), file);
}

RecoveryReadResult parseRecoveryText(std::string_view text, const std::string& file) {
  const nlohmann::json recovery = nlohmann::json::parse(text, nullptr, false);
  // (Each key's type is checked before it is read: json::value throws on a mismatch, and a
  // damaged recovery file must not stop the editor from starting; found by the fuzzer.)
  const auto format = recovery.is_object() ? recovery.find("format") : recovery.end();
  if (recovery.is_discarded() || !recovery.is_object() || format == recovery.end() || !format->is_string() ||
      format->get<std::string>() != kRecoveryFormatName ||
      !recovery.contains("style") || !recovery["style"].is_object())
    return {std::nullopt, file + ": not an AOAS recovery file"};
  StyleLoadResult loaded = parseStyle(recovery["style"].dump(), file + "#/style");
  if (!loaded.ok()) return {std::nullopt, loaded.errors.front()};
  const auto path = recovery.find("documentPath");
  const std::string documentPath = (path != recovery.end() && path->is_string()) ? path->get<std::string>() : "";
  return {RecoveredSession{std::move(*loaded.style), documentPath}, ""};
}

std::string removeRecoveryFile(const std::string& file) {
  std::error_code ec;
  fs::remove(file, ec);
  return ec ? "cannot remove the recovery file " + file + ": " + ec.message() : "";
}

std::string recoveryLockFile(const std::string& recoveryFile) {
  return fs::path(recoveryFile).replace_extension(".lock").string();
}

RecoveryFileLock RecoveryFileLock::tryLock(const std::string& recoveryFile, std::string* error) {
  const std::string lockFile = recoveryLockFile(recoveryFile);
  // An editor that quits removes its lock file: a lock taken on the file it removed guards
  // nothing, so take it again on the one now at that path.
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int fd = ::open(lockFile.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
    if (fd < 0) {
      if (error) *error = "cannot open the recovery lock file " + lockFile + ": " + std::strerror(errno);
      return {};
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int why = errno;
      ::close(fd);
      if (why != EWOULDBLOCK && error) *error = "cannot lock " + lockFile + ": " + std::strerror(why);
      return {};
    }
    struct stat opened {}, atPath {};
    if (::fstat(fd, &opened) == 0 && ::stat(lockFile.c_str(), &atPath) == 0 && opened.st_dev == atPath.st_dev &&
        opened.st_ino == atPath.st_ino) {
      RecoveryFileLock lock;
      lock.fd_ = fd;
      lock.file_ = recoveryFile;
      return lock;
    }
    ::close(fd);
  }
  return {};
}

RecoveryFileLock::~RecoveryFileLock() {
  if (fd_ >= 0) ::close(fd_);
}

RecoveryFileLock::RecoveryFileLock(RecoveryFileLock&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), file_(std::move(other.file_)) {}

RecoveryFileLock& RecoveryFileLock::operator=(RecoveryFileLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    file_ = std::move(other.file_);
  }
  return *this;
}

std::string RecoveryFileLock::removeFiles() {
  if (!locked()) return "";
  // The recovery file first: a lock file without one is never offered.
  const std::string error = removeRecoveryFile(file_);
  std::error_code ignored;
  fs::remove(recoveryLockFile(file_), ignored);
  ::close(fd_);
  fd_ = -1;
  return error;
}

RecoveryFileLock claimRecoveryFile(const std::string& folder, std::string* error) {
  const std::string stem = "recovery-" + std::to_string(::getpid());
  for (int n = 0; n < kMaxOwnNameTries; ++n) {
    const std::string name = (n == 0 ? stem : stem + "-" + std::to_string(n)) + ".json";
    const std::string file = (fs::path(folder) / name).string();
    std::string lockError;
    RecoveryFileLock lock = RecoveryFileLock::tryLock(file, &lockError);
    if (!lockError.empty()) {
      *error = lockError;
      return {};
    }
    std::error_code ec;
    if (lock.locked() && !fs::exists(file, ec)) return lock;
  }
  *error = "no free recovery file name in " + folder + " (" + stem + "-" + std::to_string(kMaxOwnNameTries - 1) +
           ".json is taken)";
  return {};
}

std::vector<RecoveryFileLock> findOrphanedRecoveryFiles(const std::string& folder,
                                                        std::vector<std::string>* warnings) {
  std::vector<std::pair<fs::file_time_type, RecoveryFileLock>> found;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    if (!isRecoveryFileName(it->path().filename().string())) continue;
    const std::string file = it->path().string();
    std::string error;
    RecoveryFileLock lock = RecoveryFileLock::tryLock(file, &error);
    if (!error.empty() && warnings) warnings->push_back(error);
    if (!lock.locked()) continue;  // its editor is running
    std::error_code gone;
    const fs::file_time_type written = fs::last_write_time(file, gone);
    if (gone) {
      lock.removeFiles();  // its editor quit meanwhile; the lock file is this process's own
      continue;
    }
    found.emplace_back(written, std::move(lock));
  }
  if (ec && warnings) warnings->push_back("cannot list the recovery files in " + folder + ": " + ec.message());
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<RecoveryFileLock> orphans;
  for (auto& [written, lock] : found) orphans.push_back(std::move(lock));
  return orphans;
}

RecoveryAction AutosaveSchedule::next(double now, std::uint64_t revision, bool dirty) const {
  if (!dirty) return fileWritten_ ? RecoveryAction::Remove : RecoveryAction::None;
  if (revision == writtenRevision_ || now - lastWrite_ < interval_) return RecoveryAction::None;
  return RecoveryAction::Write;
}

void AutosaveSchedule::written(double now, std::uint64_t revision) {
  lastWrite_ = now;
  writtenRevision_ = revision;
  fileWritten_ = true;
}

void AutosaveSchedule::removed() {
  fileWritten_ = false;
  writtenRevision_ = 0;
}

}  // namespace sky::editor

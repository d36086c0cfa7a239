#include "sky_core/staged_write.h"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <mutex>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sky {
namespace {

std::string reasonOf(int err) { return std::generic_category().message(err); }

// The fault: how many more bytes may be staged before a write fails (none: no fault).
struct Fault {
  std::mutex mutex;
  bool read = false;  // AOAS_FAULT_WRITE_AFTER looked at
  std::optional<std::uint64_t> bytesLeft;
};

Fault& fault() {
  static Fault f;
  return f;
}

// How many of `wanted` bytes the next write may carry: all of them, or fewer (0: fail now).
std::size_t allowedBytes(std::size_t wanted) {
  Fault& f = fault();
  const std::lock_guard<std::mutex> lock(f.mutex);
  if (!f.read) {
    f.read = true;
    if (const char* v = std::getenv("AOAS_FAULT_WRITE_AFTER"); v && *v) f.bytesLeft = std::strtoull(v, nullptr, 10);
  }
  if (!f.bytesLeft) return wanted;
  const std::size_t n = std::size_t(std::min<std::uint64_t>(*f.bytesLeft, wanted));
  *f.bytesLeft -= n;
  return n;
}

// The file a write to `target` lands in: a symbolic link's target, so the link stays a link.
std::string resolveTarget(const std::string& target) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    if (char* resolved = ::realpath(target.c_str(), nullptr)) {
      std::string r = resolved;
      std::free(resolved);
      return r;
    }
  }
  return target;
}

std::string folderOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::string stagingPathFor(const std::string& target) {
  static std::atomic<unsigned> counter{0};
  const std::string resolved = resolveTarget(target);
  const auto slash = resolved.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : resolved.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? resolved : resolved.substr(slash + 1);
  return folder + "." + name + ".aoas-tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

void setWriteFaultForTesting(std::optional<std::uint64_t> afterBytes) {
  Fault& f = fault();
  const std::lock_guard<std::mutex> lock(f.mutex);
  f.read = true;
  f.bytesLeft = afterBytes;
}

std::string stageFile(const std::string& target, std::string_view bytes, std::string* staging) {
  const std::string resolved = resolveTarget(target);
  struct stat st {};
  const bool replacing = ::stat(resolved.c_str(), &st) == 0 && S_ISREG(st.st_mode);
  const std::string temp = stagingPathFor(resolved);
  *staging = temp;
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    staging->clear();
    return reasonOf(err);
  }
  const auto fail = [&](int err, bool open) {
    if (open) ::close(fd);
    ::unlink(temp.c_str());
    staging->clear();
    return reasonOf(err);
  };
  if (replacing && ::fchmod(fd, st.st_mode & 07777) != 0) return fail(errno, true);
  for (std::size_t written = 0; written < bytes.size();) {
    const std::size_t allowed = allowedBytes(bytes.size() - written);
    if (allowed == 0) return fail(ENOSPC, true);
    const ssize_t n = ::write(fd, bytes.data() + written, allowed);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return fail(errno, true);
    if (n == 0) return fail(EIO, true);
    written += std::size_t(n);
  }
  // A full disk may only show at the flush (delayed allocation) or the close (NFS).
  if (::fsync(fd) != 0) return fail(errno, true);
  if (::close(fd) != 0) return fail(errno, false);
  return "";
}

std::string commitStagedFile(const std::string& staging, const std::string& target) {
  const std::string resolved = resolveTarget(target);
  if (::rename(staging.c_str(), resolved.c_str()) != 0) {
    const int err = errno;
    ::unlink(staging.c_str());
    return reasonOf(err);
  }
  // Make the rename itself durable; the new file is in place either way.
  const int dirFd = ::open(folderOf(resolved).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dirFd >= 0) {
    ::fsync(dirFd);
    ::close(dirFd);
  }
  return "";
}

void abandonStagedFile(const std::string& staging) {
  if (!staging.empty()) ::unlink(staging.c_str());
}

std::string writeFileStaged(const std::string& target, std::string_view bytes) {
  std::string staging;
  if (std::string reason = stageFile(target, bytes, &staging); !reason.empty()) return reason;
  return commitStagedFile(staging, target);
}

}  // namespace sky

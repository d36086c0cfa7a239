// Every file the program writes goes through one staged write: the bytes go to a hidden
// staging file beside the target (".NAME.aoas-tmp-PID-N"), every write, the flush to disk and
// the close are checked, and only then is the staging file renamed over the target. On any
// failure the staging file is removed, the target is left as it was, and the reason is the
// system's own ("No space left on device"); callers name the target, never the staging file.
//
// Fault injection, for tests: AOAS_FAULT_WRITE_AFTER=N in the environment (or
// setWriteFaultForTesting) makes the write that would carry the process's (N+1)-th staged
// byte fail with ENOSPC, as a full disk does.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace sky {

// Writes `bytes` to `target` as described above. A symbolic link is written through to its
// target; a file that is replaced keeps its permission bits. Returns "" on success, else the
// reason (strerror text).
std::string writeFileStaged(const std::string& target, std::string_view bytes);

// The two halves, for a set of files that must appear together (an export): stage each, then
// commit each; abandon what was staged when one fails. stageFile returns the reason or "", and
// the staging file's path in *staging (removed again on failure).
std::string stageFile(const std::string& target, std::string_view bytes, std::string* staging);
std::string commitStagedFile(const std::string& staging, const std::string& target);
void abandonStagedFile(const std::string& staging);

// The staging name for `target` (its folder, a hidden name); exposed for tests.
std::string stagingPathFor(const std::string& target);

// Tests: fail the staged write that would carry byte `afterBytes` + 1 of this process's
// staged bytes from now on (nullopt: no fault). Overrides AOAS_FAULT_WRITE_AFTER.
void setWriteFaultForTesting(std::optional<std::uint64_t> afterBytes);

}  // namespace sky

// libFuzzer target: the editor's own file readers from bytes (AOAS_FUZZ): the recovery file
// (which holds a style) and the settings file. The first byte picks the reader. Any input must
// give a result or a message, never a crash, a hang or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "editor/recovery.h"
#include "editor/settings.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] & 1) {
    const sky::editor::RecoveryReadResult r = sky::editor::parseRecoveryText(text, "recovery.json");
    if (!r.session && r.error.empty()) {
      std::fprintf(stderr, "a recovery file refused with no message\n");
      std::abort();
    }
  } else {
    std::string warning;
    const sky::editor::EditorSettings s = sky::editor::parseSettingsText(text, "settings.json", &warning);
    if (s.windowWidth <= 0 || s.windowHeight <= 0 || s.recentFiles.size() > sky::editor::kMaxRecentFiles) {
      std::fprintf(stderr, "settings out of their bounds\n");
      std::abort();
    }
  }
  return 0;
}

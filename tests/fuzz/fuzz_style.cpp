// libFuzzer target: the style loader from bytes (AOAS_FUZZ, tests/fuzz/CMakeLists.txt). Any
// input must give either a style or error lines naming the source and a JSON pointer, never a
// crash, a hang or a sanitizer report; an accepted style must save to text that loads back to
// the same text (load -> save never changes a style).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <string_view>

#include "sky_core/style_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const sky::StyleLoadResult loaded = sky::parseStyle(text, "fuzz.json");
  if (!loaded.ok()) {
    if (loaded.errors.empty()) {
      std::fprintf(stderr, "refused with no message\n");
      std::abort();
    }
    for (const std::string& e : loaded.errors)
      if (e.rfind("fuzz.json: ", 0) != 0) {
        std::fprintf(stderr, "a message without its source: %s\n", e.c_str());
        std::abort();
      }
    return 0;
  }
  const std::string saved = sky::serializeStyle(*loaded.style);
  const sky::StyleLoadResult again = sky::parseStyle(saved, "saved.json");
  if (!again.ok() || sky::serializeStyle(*again.style) != saved) {
    std::fprintf(stderr, "an accepted style does not round-trip: %s\n", again.ok() ? "text differs" : again.errors[0].c_str());
    std::abort();
  }
  return 0;
}

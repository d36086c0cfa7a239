// The one staged write every file goes through (sky_core/staged_write.h): a writer
// that fails at byte N, for every N across a file, leaves the target as it was and no
// staging file, and says the system's reason; the style saver on top of it names the file
// the user asked for.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "sky_core/staged_write.h"
#include "sky_core/style_json.h"

namespace fs = std::filesystem;

namespace {

struct Folder {
  fs::path path;
  Folder() {
    std::string pattern = (fs::temp_directory_path() / "aoas-staged-test-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Faults are process-wide: each test restores "none".
struct FaultScope {
  explicit FaultScope(std::uint64_t afterBytes) { sky::setWriteFaultForTesting(afterBytes); }
  ~FaultScope() { sky::setWriteFaultForTesting(std::nullopt); }
};

}  // namespace

TEST_SUITE("staged_write") {

TEST_CASE("staged write: a writer failing at any byte leaves the old file and nothing else") {
  Folder dir;
  const std::string target = (dir.path / "file.json").string();
  std::string content;
  for (int i = 0; i < 5000; ++i) content += char('a' + i % 26);
  for (const std::uint64_t n : {std::uint64_t(0), std::uint64_t(1), std::uint64_t(4095), std::uint64_t(4096),
                                std::uint64_t(4999)}) {
    CAPTURE(n);
    SUBCASE("replacing a file") {
      { std::ofstream(target, std::ios::binary) << "old"; }
      {
        const FaultScope fault(n);
        CHECK(sky::writeFileStaged(target, content) == "No space left on device");
      }
      CHECK(readAll(target) == "old");
      CHECK(dir.names() == std::vector<std::string>{"file.json"});
    }
    SUBCASE("a new file") {
      {
        const FaultScope fault(n);
        CHECK(sky::writeFileStaged(target, content) == "No space left on device");
      }
      CHECK(dir.names().empty());
    }
  }
  SUBCASE("enough room: the whole file, in place, nothing else") {
    const FaultScope fault(5000);
    CHECK(sky::writeFileStaged(target, content) == "");
    CHECK(readAll(target) == content);
    CHECK(dir.names() == std::vector<std::string>{"file.json"});
  }
}

TEST_CASE("staged write: the fault counts bytes across files, as a disk filling up does") {
  Folder dir;
  const FaultScope fault(10);
  CHECK(sky::writeFileStaged((dir.path / "a").string(), "123456") == "");
  CHECK(sky::writeFileStaged((dir.path / "b").string(), "123456") == "No space left on device");
  CHECK(dir.names() == std::vector<std::string>{"a"});
}

TEST_CASE("staged write: a set is staged, then committed, and an abandoned one leaves nothing") {
  Folder dir;
  const std::string a = (dir.path / "a.png").string(), b = (dir.path / "b.json").string();
  std::string sa, sb;
  REQUIRE(sky::stageFile(a, "A", &sa) == "");
  REQUIRE(sky::stageFile(b, "B", &sb) == "");
  CHECK(fs::path(sa).parent_path() == dir.path);
  CHECK(fs::path(sa).filename().string().rfind(".a.png.aoas-tmp-", 0) == 0);  // hidden, beside the target
  CHECK_FALSE(fs::exists(a));
  CHECK(sky::commitStagedFile(sa, a) == "");
  sky::abandonStagedFile(sb);
  CHECK(dir.names() == std::vector<std::string>{"a.png"});
  CHECK(readAll(a) == "A");
}

TEST_CASE("staged write: a symbolic link is written through, and stays a link") {
  Folder dir;
  const fs::path real = dir.path / "real.json", link = dir.path / "link.json";
  { std::ofstream(real) << "old"; }
  fs::create_symlink(real, link);
  CHECK(sky::writeFileStaged(link.string(), "new") == "");
  CHECK(fs::is_symlink(link));
  CHECK(readAll(real) == "new");
}

TEST_CASE("style save on a full disk: the message names the file and says why, the old file stays") {
  Folder dir;
  const std::string path = (dir.path / "sky.json").string();
  { std::ofstream(path) << "{}\n"; }
  const FaultScope fault(100);
  CHECK(sky::saveStyleFile(sky::defaultStyle(), path) == "cannot save " + path + ": No space left on device");
  CHECK(readAll(path) == "{}\n");
  CHECK(dir.names() == std::vector<std::string>{"sky.json"});
}

}  // TEST_SUITE

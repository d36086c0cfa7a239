// The style file format: presets, the bad-file corpus (tests/bad_styles/expected.txt), unknown
// keys, exact number round trips, atomic saving, and agreement between the loader and
// styles/aoas-style.schema.json.
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sky_core/style_fields.h"
#include "sky_core/style_json.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kSourceDir = AOAS_SOURCE_DIR;
const fs::path kStylesDir = kSourceDir / "styles";
const fs::path kBadStylesDir = kSourceDir / "tests" / "bad_styles";
const char* const kSchemaFile = "aoas-style.schema.json";

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE_MESSAGE(in.good(), "cannot open " << path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  REQUIRE_MESSAGE(out.good(), "cannot write " << path);
}

std::vector<fs::path> presetFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kStylesDir))
    if (entry.path().extension() == ".json" && entry.path().filename() != kSchemaFile) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A fresh folder under the system's temporary directory, removed with its contents.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "aoas-style-test-XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::vector<std::string> listFolder(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += line + "\n";
  return out;
}

// Every field that differs between two styles, doubles compared bit for bit (so -0.0 != 0.0).
std::vector<std::string> differences(const sky::Style& a, const sky::Style& b) {
  std::vector<std::string> out;
  const auto number = [&](const std::string& name, double x, double y) {
    if (std::bit_cast<std::uint64_t>(x) != std::bit_cast<std::uint64_t>(y))
      out.push_back(name + ": " + json(x).dump() + " vs " + json(y).dump());
  };
  const auto rgb = [&](const std::string& name, const sky::Rgb& x, const sky::Rgb& y) {
    for (std::size_t i = 0; i < 3; ++i) number(name + "[" + std::to_string(i) + "]", x[i], y[i]);
  };
  const auto same = [&](const std::string& name, bool equal) {
    if (!equal) out.push_back(name);
  };
  same("name", a.name == b.name);
  same("description", a.description == b.description);
  const auto &aa = a.atmosphere, &ba = b.atmosphere;
  number("atmosphere.planetRadiusKm", aa.planetRadiusKm, ba.planetRadiusKm);
  number("atmosphere.atmosphereHeightKm", aa.atmosphereHeightKm, ba.atmosphereHeightKm);
  number("atmosphere.rayleighScaleHeightKm", aa.rayleighScaleHeightKm, ba.rayleighScaleHeightKm);
  number("atmosphere.mieScaleHeightKm", aa.mieScaleHeightKm, ba.mieScaleHeightKm);
  same("atmosphere.ozone.enabled", aa.ozone.enabled == ba.ozone.enabled);
  rgb("atmosphere.ozone.absorptionPerKm", aa.ozone.absorptionPerKm, ba.ozone.absorptionPerKm);
  number("atmosphere.ozone.peakAltitudeKm", aa.ozone.peakAltitudeKm, ba.ozone.peakAltitudeKm);
  number("atmosphere.ozone.widthKm", aa.ozone.widthKm, ba.ozone.widthKm);
  rgb("scattering.rayleighPerKm", a.scattering.rayleighPerKm, b.scattering.rayleighPerKm);
  rgb("scattering.miePerKm", a.scattering.miePerKm, b.scattering.miePerKm);
  rgb("scattering.mieAbsorptionPerKm", a.scattering.mieAbsorptionPerKm, b.scattering.mieAbsorptionPerKm);
  number("scattering.mieAnisotropy", a.scattering.mieAnisotropy, b.scattering.mieAnisotropy);
  number("sun.azimuthDeg", a.sun.azimuthDeg, b.sun.azimuthDeg);
  number("sun.elevationDeg", a.sun.elevationDeg, b.sun.elevationDeg);
  rgb("sun.color", a.sun.color, b.sun.color);
  number("sun.intensity", a.sun.intensity, b.sun.intensity);
  same("sun.disk.visible", a.sun.disk.visible == b.sun.disk.visible);
  number("sun.disk.angularRadiusDeg", a.sun.disk.angularRadiusDeg, b.sun.disk.angularRadiusDeg);
  number("sun.disk.intensity", a.sun.disk.intensity, b.sun.disk.intensity);
  number("sun.disk.limbDarkening", a.sun.disk.limbDarkening, b.sun.disk.limbDarkening);
  number("viewer.altitudeKm", a.viewer.altitudeKm, b.viewer.altitudeKm);
  number("ambiguity.radiusDeg", a.ambiguity.radiusDeg, b.ambiguity.radiusDeg);
  number("ambiguity.grainDeg", a.ambiguity.grainDeg, b.ambiguity.grainDeg);
  same("ambiguity.seed", a.ambiguity.seed == b.ambiguity.seed);
  const auto &ac = a.clouds, &bc = b.clouds;
  same("clouds.projection", ac.projection == bc.projection);
  same("clouds.type", ac.type == bc.type);
  same("clouds.noise", ac.noise == bc.noise);
  number("clouds.layer.baseKm", ac.layer.baseKm, bc.layer.baseKm);
  number("clouds.layer.thicknessKm", ac.layer.thicknessKm, bc.layer.thicknessKm);
  number("clouds.windDeg", ac.windDeg, bc.windDeg);
  number("clouds.coverage", ac.coverage, bc.coverage);
  number("clouds.density", ac.density, bc.density);
  same("clouds.complexity", ac.complexity == bc.complexity);
  number("clouds.scaleDeg", ac.scaleDeg, bc.scaleDeg);
  number("clouds.softness", ac.softness, bc.softness);
  same("clouds.seed", ac.seed == bc.seed);
  rgb("clouds.color", ac.color, bc.color);
  same("clouds.shapes.size", ac.shapes.size() == bc.shapes.size());
  for (std::size_t i = 0; i < std::min(ac.shapes.size(), bc.shapes.size()); ++i) {
    const auto &x = ac.shapes[i], &y = bc.shapes[i];
    const std::string at = "clouds.shapes[" + std::to_string(i) + "].";
    same(at + "kind", x.kind == y.kind);
    same(at + "points.size", x.points.size() == y.points.size());
    for (std::size_t k = 0; k < std::min(x.points.size(), y.points.size()); ++k) {
      number(at + "points[" + std::to_string(k) + "].azimuthDeg", x.points[k].azimuthDeg, y.points[k].azimuthDeg);
      number(at + "points[" + std::to_string(k) + "].elevationDeg", x.points[k].elevationDeg, y.points[k].elevationDeg);
    }
    number(at + "radiusDeg", x.radiusDeg, y.radiusDeg);
    number(at + "strength", x.strength, y.strength);
    same(at + "closed", x.closed == y.closed);
    number(at + "widthDeg", x.widthDeg, y.widthDeg);
    same(at + "fill", x.fill == y.fill);
  }
  same("ground.mode", a.ground.mode == b.ground.mode);
  rgb("ground.color", a.ground.color, b.ground.color);
  same("render.model", a.render.model == b.render.model);
  same("render.viewSamples", a.render.viewSamples == b.render.viewSamples);
  same("render.lightSamples", a.render.lightSamples == b.render.lightSamples);
  number("tonemap.exposure", a.tonemap.exposure, b.tonemap.exposure);
  same("tonemap.op", a.tonemap.op == b.tonemap.op);
  same("extras", a.extras == b.extras);
  same("unknown", a.unknown == b.unknown);
  return out;
}

#define CHECK_SAME_STYLE(a, b)                            \
  do {                                                    \
    const auto diffs = differences((a), (b));             \
    CHECK_MESSAGE(diffs.empty(), joinLines(diffs));       \
  } while (false)

sky::Style loadOk(const std::string& path) {
  const sky::StyleLoadResult r = sky::loadStyleFile(path);
  INFO(joinLines(r.errors) << joinLines(r.warnings));
  REQUIRE(r.ok());
  return *r.style;
}

// The corpus description: file name -> the messages, "error: ..." / "warning: ..." lines.
std::map<std::string, std::vector<std::string>> readExpectations() {
  std::map<std::string, std::vector<std::string>> expected;
  std::istringstream in(readFile(kBadStylesDir / "expected.txt"));
  std::string line;
  std::string current;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("== ", 0) == 0) {
      current = line.substr(3);
      REQUIRE_MESSAGE(!expected.count(current), "expected.txt lists " << current << " twice");
      expected[current];
    } else {
      REQUIRE_MESSAGE(!current.empty(), "expected.txt: a message before the first \"== file\": " << line);
      REQUIRE_MESSAGE((line.rfind("error: ", 0) == 0 || line.rfind("warning: ", 0) == 0),
                      "expected.txt: not an error or warning line: " << line);
      expected[current].push_back(line);
    }
  }
  return expected;
}

std::vector<std::string> reported(const sky::StyleLoadResult& r) {
  std::vector<std::string> lines;
  for (const auto& e : r.errors) lines.push_back("error: " + e);
  for (const auto& w : r.warnings) lines.push_back("warning: " + w);
  return lines;
}

}  // namespace

TEST_SUITE("style_json") {

TEST_CASE("style: every preset loads without errors or warnings and says what it is for") {
  const auto files = presetFiles();
  std::set<std::string> names;
  for (const auto& f : files) names.insert(f.filename().string());
  for (const char* required : {"default.json", "earth-noon.json", "earth-sunset.json", "green-sky.json",
                               "custom-sun.json", "ambiguity.json", "winnie-the-pooh.json",
                               "futuristic-city.json", "mars-sunset.json"})
    CHECK_MESSAGE(names.count(required), "missing preset styles/" << required);
  for (const auto& file : files) {
    CAPTURE(file);
    const sky::StyleLoadResult r = sky::loadStyleFile(file.string());
    CHECK_MESSAGE(r.errors.empty(), joinLines(r.errors));
    CHECK_MESSAGE(r.warnings.empty(), joinLines(r.warnings));
    REQUIRE(r.ok());
    CHECK_FALSE(r.style->name.empty());
    CHECK(r.style->description.size() > 40);
  }
}

TEST_CASE("style: load -> save -> load gives the same style, and saving again the same bytes") {
  TempDir dir;
  for (const auto& file : presetFiles()) {
    CAPTURE(file);
    const sky::Style first = loadOk(file.string());
    const std::string a = dir / "a.json", b = dir / "b.json";
    REQUIRE(sky::saveStyleFile(first, a) == "");
    const sky::Style second = loadOk(a);
    CHECK_SAME_STYLE(first, second);
    REQUIRE(sky::saveStyleFile(second, b) == "");
    CHECK(readFile(a) == readFile(b));
    CHECK(readFile(a) == sky::serializeStyle(first));
    CHECK(listFolder(dir.path()) == std::vector<std::string>{"a.json", "b.json"});
  }
}

TEST_CASE("style: the built-in default is styles/default.json and Style{}") {
  const sky::Style parsed = loadOk((kStylesDir / "default.json").string());
  CHECK_SAME_STYLE(sky::defaultStyle(), parsed);
  sky::Style plain;
  plain.name = sky::defaultStyle().name;
  plain.description = sky::defaultStyle().description;
  // New styles choose their tier ("auto"); Style{} is what a file without render.model
  // means, which stays "oneil" so that version-1 files keep their look.
  CHECK((plain.render.model == sky::ModelTier::ONeil));
  plain.render.model = sky::ModelTier::Auto;
  // ... and the clouds on the layer, marched at the cheapest tier within the budget, from the
  // baked noise (a file without those keys keeps the dome, balanced and the computed noise).
  CHECK((plain.clouds.projection == sky::CloudProjection::Dome));
  CHECK((plain.clouds.noise == sky::CloudNoise::Procedural));
  plain.clouds.projection = sky::CloudProjection::Layer;
  plain.render.cloudTier = sky::CloudTier::Auto;
  plain.clouds.noise = sky::CloudNoise::Baked;
  CHECK_SAME_STYLE(plain, sky::defaultStyle());
}

TEST_CASE("style: the Earth presets use Bruneton's constants") {
  const sky::Style reference;
  for (const char* name : {"earth-noon.json", "earth-sunset.json"}) {
    CAPTURE(name);
    const sky::Style s = loadOk((kStylesDir / name).string());
    CHECK(s.scattering.rayleighPerKm == sky::Rgb{5.802e-3, 13.558e-3, 33.1e-3});
    CHECK(s.scattering.miePerKm == sky::Rgb{3.996e-3, 3.996e-3, 3.996e-3});
    CHECK(s.scattering.mieAbsorptionPerKm == sky::Rgb{0.444e-3, 0.444e-3, 0.444e-3});
    CHECK(s.scattering.mieAnisotropy == 0.8);
    CHECK(s.atmosphere.rayleighScaleHeightKm == 8.0);
    CHECK(s.atmosphere.mieScaleHeightKm == 1.2);
    CHECK(s.atmosphere.ozone.enabled);
    CHECK(s.atmosphere.ozone.absorptionPerKm == sky::Rgb{0.650e-3, 1.881e-3, 0.085e-3});
    CHECK(s.atmosphere.ozone.peakAltitudeKm == 25.0);
    CHECK(s.atmosphere.ozone.widthKm == 30.0);  // the tent spans 10..40 km
  }
}

TEST_CASE("style: winnie-the-pooh draws a smiley (two eyes, a mouth along an arc) and a filled closed heart ahead") {
  const sky::Style s = loadOk((kStylesDir / "winnie-the-pooh.json").string());
  REQUIRE(s.clouds.shapes.size() == 3);
  const auto& eyes = s.clouds.shapes[0];
  const auto& heart = s.clouds.shapes[1];
  const auto& mouth = s.clouds.shapes[2];
  CHECK(eyes.kind == sky::CloudShapeKind::Points);
  CHECK(eyes.points.size() == 2);
  CHECK(heart.kind == sky::CloudShapeKind::Spline);
  CHECK(heart.closed);
  CHECK(heart.fill);
  CHECK(mouth.kind == sky::CloudShapeKind::Spline);
  CHECK(!mouth.closed);
  CHECK(mouth.points.size() >= 3);
  for (const auto& shape : s.clouds.shapes) {
    for (const auto& p : shape.points) {
      CHECK(std::abs(p.azimuthDeg) <= 45.0);
      CHECK(p.elevationDeg >= 15.0);
      CHECK(p.elevationDeg <= 50.0);
    }
  }
}

TEST_CASE("style: each bad file is refused (or warned about) with exactly the expected messages") {
  const auto expected = readExpectations();
  std::set<std::string> corpus;
  for (const auto& entry : fs::directory_iterator(kBadStylesDir))
    if (entry.path().filename() != "expected.txt") corpus.insert(entry.path().filename().string());
  for (const auto& name : corpus) CHECK_MESSAGE(expected.count(name), "expected.txt has no entry for " << name);

  for (const auto& entry : expected) {
    const std::string& name = entry.first;  // not a structured binding: clang 14 cannot CAPTURE one
    const auto& lines = entry.second;
    CAPTURE(name);
    REQUIRE_MESSAGE(corpus.count(name), "expected.txt lists a file that does not exist: " << name);
    const bool refused = std::any_of(lines.begin(), lines.end(), [](const std::string& l) { return l.rfind("error: ", 0) == 0; });

    const sky::StyleLoadResult fromText = sky::parseStyle(readFile(kBadStylesDir / name), name);
    CHECK(joinLines(reported(fromText)) == joinLines(lines));
    CHECK(fromText.style.has_value() == !refused);
    CHECK(fromText.ok() == !refused);

    // The file loader reports the same, prefixed with the path as given.
    const std::string path = (kBadStylesDir / name).string();
    std::vector<std::string> withPath;
    for (const auto& line : lines) {
      const auto at = line.find(name + ":");
      REQUIRE(at != std::string::npos);
      withPath.push_back(line.substr(0, at) + path + line.substr(at + name.size()));
    }
    const sky::StyleLoadResult fromFile = sky::loadStyleFile(path);
    CHECK(joinLines(reported(fromFile)) == joinLines(withPath));
    CHECK(fromFile.style.has_value() == !refused);
  }
}

TEST_CASE("style: the message names the file, the pointer, the value and what was expected") {
  const auto r = sky::parseStyle(R"({"format": "aoas-style", "version": 1, "sun": {"elevationDeg": "high"}})", "sunset.json");
  CHECK_FALSE(r.style.has_value());
  CHECK(r.errors == std::vector<std::string>{"sunset.json: /sun/elevationDeg: expected a number in [-90, 90], got \"high\""});
}

TEST_CASE("style: things that are not style files are refused without crashing") {
  TempDir dir;

  SUBCASE("a directory") {
    const auto r = sky::loadStyleFile(dir.path().string());
    CHECK(r.errors == std::vector<std::string>{dir.path().string() + ": is a directory, not a style file"});
    CHECK_FALSE(r.style.has_value());
  }
  SUBCASE("a missing file") {
    const std::string path = dir / "missing.json";
    CHECK(sky::loadStyleFile(path).errors == std::vector<std::string>{path + ": cannot open: No such file or directory"});
  }
  SUBCASE("a file over 16 MiB, refused before it is read") {
    const std::string path = dir / "huge.json";
    writeFile(path, "{}");
    fs::resize_file(path, sky::kMaxStyleFileBytes + 1);
    CHECK(sky::loadStyleFile(path).errors ==
          std::vector<std::string>{path + ": is larger than 16 MiB (16777216 bytes), the limit for style files"});
  }
  SUBCASE("an endless device, read only up to the limit") {
    CHECK(sky::loadStyleFile("/dev/zero").errors ==
          std::vector<std::string>{"/dev/zero: is larger than 16 MiB (16777216 bytes), the limit for style files"});
  }
  SUBCASE("text over 16 MiB") {
    const std::string text(sky::kMaxStyleFileBytes + 1, ' ');
    CHECK(sky::parseStyle(text, "big.json").errors ==
          std::vector<std::string>{"big.json: is larger than 16 MiB (16777216 bytes), the limit for style files"});
  }
  SUBCASE("whitespace only, and a byte order mark with nothing after it") {
    CHECK(sky::parseStyle(" \n\t\r\n", "blank.json").errors ==
          std::vector<std::string>{"blank.json: is empty (expected a JSON object with \"format\": \"aoas-style\")"});
    const auto r = sky::parseStyle("\xEF\xBB\xBF", "bom.json");
    CHECK(r.errors == std::vector<std::string>{"bom.json: is empty (expected a JSON object with \"format\": \"aoas-style\")"});
    CHECK(r.warnings == std::vector<std::string>{"bom.json: starts with a UTF-8 byte order mark, ignored (saving writes none)"});
  }
  SUBCASE("100000 nested arrays: no stack overflow") {
    const std::string text = std::string(100000, '[') + std::string(100000, ']');
    CHECK(sky::parseStyle(text, "deep.json").errors ==
          std::vector<std::string>{"deep.json: line 1, column 65: nested deeper than 64 levels, the limit for style files"});
  }
  SUBCASE("a spline of 100000 points") {
    std::string points;
    for (int i = 0; i < 100000; ++i) points += std::string(i ? "," : "") + R"({"azimuthDeg":0,"elevationDeg":20})";
    const std::string text = R"({"format":"aoas-style","version":1,"clouds":{"shapes":[{"kind":"spline","points":[)" + points + "]}]}}";
    CHECK(sky::parseStyle(text, "long.json").errors ==
          std::vector<std::string>{"long.json: /clouds/shapes/0/points: expected an array of 2 to 256 points, got an array of 100000 elements"});
  }
}

TEST_CASE("style: all errors are reported, up to a limit, then counted") {
  json doc = {{"format", "aoas-style"}, {"version", 1}};
  json shape = {{"kind", "points"}, {"points", json::array({{{"azimuthDeg", 0}, {"elevationDeg", 20}}})}, {"strength", 11}};
  doc["clouds"]["shapes"] = json::array();
  for (int i = 0; i < 64; ++i) doc["clouds"]["shapes"].push_back(shape);
  const auto r = sky::parseStyle(doc.dump(), "many.json");
  REQUIRE(r.errors.size() == sky::kMaxReportedStyleErrors + 1);
  CHECK(r.errors.front() == "many.json: /clouds/shapes/0/strength: expected a number in [0, 10], got 11");
  CHECK(r.errors[49] == "many.json: /clouds/shapes/49/strength: expected a number in [0, 10], got 11");
  CHECK(r.errors.back() == "many.json: 14 more errors not shown");
  CHECK_FALSE(r.style.has_value());
}

TEST_CASE("style: unknown keys are warned about, kept, and written back where they were") {
  const fs::path file = kBadStylesDir / "unknown_keys.json";
  const json original = json::parse(readFile(file));
  const sky::StyleLoadResult r = sky::parseStyle(readFile(file), "x.json");
  REQUIRE(r.ok());
  CHECK(r.warnings == std::vector<std::string>{
                          "x.json: /sun/glow: unknown key, kept",
                          "x.json: /clouds/shapes/0/points/0/label: unknown key, kept",
                          "x.json: /clouds/shapes/0/tag: unknown key, kept",
                          "x.json: /clouds/shapes/0/widthDeg: not used by \"points\" shapes, kept",
                          "x.json: /author: unknown key, kept",
                      });
  const json expectedUnknown = {
      {"/author", original["author"]},
      {"/sun/glow", 0.5},
      {"/clouds/shapes/0/points/0/label", "eye"},
      {"/clouds/shapes/0/tag", 1},
      {"/clouds/shapes/0/widthDeg", 4},
  };
  CHECK(r.style->unknown == expectedUnknown);
  CHECK(r.style->extras == original["extras"]);

  const std::string saved = sky::serializeStyle(*r.style);
  const json written = json::parse(saved);
  for (const auto& item : expectedUnknown.items()) {
    const std::string pointer = item.key();  // not a structured binding: clang 14 cannot CAPTURE one
    const auto& value = item.value();
    CAPTURE(pointer);
    CHECK(written.at(json::json_pointer(pointer)) == value);
  }
  CHECK(written["extras"] == original["extras"]);
  // Kept keys follow the known ones of their object.
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(saved);
  CHECK(ordered["sun"].items().begin().key() == "azimuthDeg");
  CHECK(std::prev(ordered["sun"].end()).key() == "glow");
  CHECK(std::prev(ordered.end()).key() == "author");

  const sky::StyleLoadResult again = sky::parseStyle(saved, "x.json");
  REQUIRE(again.ok());
  CHECK(again.warnings == r.warnings);
  CHECK_SAME_STYLE(*r.style, *again.style);
  CHECK(sky::serializeStyle(*again.style) == saved);

  SUBCASE("a kept key whose shape was removed is dropped") {
    sky::Style edited = *r.style;
    edited.clouds.shapes.clear();
    const json out = json::parse(sky::serializeStyle(edited));
    CHECK(out["clouds"]["shapes"] == json::array());
    CHECK(out["sun"]["glow"] == 0.5);
  }
  SUBCASE("a kept key that became a known one gives way to the style's value") {
    sky::Style edited = *r.style;
    edited.clouds.shapes[0].kind = sky::CloudShapeKind::Spline;
    edited.clouds.shapes[0].points.push_back({10.0, 20.0});
    edited.clouds.shapes[0].widthDeg = 7.0;
    const json out = json::parse(sky::serializeStyle(edited));
    CHECK(out["clouds"]["shapes"][0]["widthDeg"] == 7.0);
    CHECK(out["clouds"]["shapes"][0]["tag"] == 1);
  }
}

TEST_CASE("style: numbers round-trip exactly") {
  sky::Style s;
  s.atmosphere.planetRadiusKm = 6360.000000000001;
  s.scattering.rayleighPerKm = {0.1, 1e-300, 5e-324};
  s.scattering.mieAnisotropy = std::nextafter(0.8, 1.0);
  s.sun.azimuthDeg = -0.0;
  s.sun.elevationDeg = 1.0 / 3.0;
  s.sun.intensity = 1e6;
  s.ambiguity.seed = 0;
  s.clouds.seed = 4294967295u;
  s.render.viewSamples = 1024;
  s.render.lightSamples = 1;
  s.clouds.shapes.push_back({sky::CloudShapeKind::Spline, {{-359.99999999999994, -90.0}, {0.1, 89.99999999999999}}, 5.0, 0.7, false, 1e-9, true});
  const std::string text = sky::serializeStyle(s);
  for (const char* literal : {"6360.000000000001", "0.1,", "1e-300", "5e-324", "-0.0", "0.3333333333333333",
                              "4294967295", "-359.99999999999994", "89.99999999999999", "1e-09"})
    CHECK_MESSAGE(text.find(literal) != std::string::npos, "missing " << literal << " in\n" << text);
  const sky::StyleLoadResult r = sky::parseStyle(text, "n.json");
  REQUIRE(r.ok());
  CHECK_SAME_STYLE(s, *r.style);
  CHECK(sky::serializeStyle(*r.style) == text);
}

TEST_CASE("style: the canonical form: documented key order, one final newline") {
  const std::string text = sky::serializeStyle(sky::defaultStyle());
  CHECK(text.back() == '\n');
  CHECK(text[text.size() - 2] == '}');
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  CHECK(keys == std::vector<std::string>{"format", "version", "name", "description", "atmosphere", "scattering", "sun",
                                         "viewer", "ambiguity", "clouds", "ground", "render", "tonemap", "extras"});
  CHECK(text.find("\"color\": [1.0, 1.0, 1.0]") != std::string::npos);
  CHECK(json(sky::styleToJson(sky::defaultStyle())) == json::parse(text));
  sky::Style reference = sky::defaultStyle();
  reference.render.model = sky::ModelTier::Reference;
  CHECK(sky::styleToJson(reference)["render"]["model"] == "integrated");
}

TEST_CASE("style: saving replaces the file atomically and never leaves a truncated one") {
  TempDir dir;

  SUBCASE("success replaces the old file, keeps its mode, leaves no temporary file") {
    const std::string path = dir / "style.json";
    writeFile(path, "old\n");
    REQUIRE(::chmod(path.c_str(), 0640) == 0);
    CHECK(sky::saveStyleFile(sky::defaultStyle(), path) == "");
    CHECK(readFile(path) == sky::serializeStyle(sky::defaultStyle()));
    struct stat st {};
    REQUIRE(::stat(path.c_str(), &st) == 0);
    CHECK((st.st_mode & 07777) == 0640);
    CHECK(listFolder(dir.path()) == std::vector<std::string>{"style.json"});
  }
  SUBCASE("a symbolic link is written through to its target") {
    const std::string target = dir / "target.json", link = dir / "link.json";
    writeFile(target, "old\n");
    fs::create_symlink(target, link);
    CHECK(sky::saveStyleFile(sky::defaultStyle(), link) == "");
    CHECK(fs::is_symlink(link));
    CHECK(readFile(target) == sky::serializeStyle(sky::defaultStyle()));
    CHECK(listFolder(dir.path()) == std::vector<std::string>{"link.json", "target.json"});
  }
  SUBCASE("the folder is a regular file: nothing can be created") {
    const std::string parent = dir / "not-a-folder";
    writeFile(parent, "x");
    const std::string path = parent + "/style.json";
    CHECK(sky::saveStyleFile(sky::defaultStyle(), path) ==
          "cannot save " + path + ": Not a directory");
    CHECK(readFile(parent) == "x");
  }
  SUBCASE("the rename fails (the target is a non-empty folder): it stays, the temporary file goes") {
    const std::string path = dir / "style.json";
    fs::create_directory(path);
    writeFile(path + "/keep.txt", "keep");
    CHECK(sky::saveStyleFile(sky::defaultStyle(), path) ==
          "cannot save " + path + ": Is a directory");
    CHECK(readFile(path + "/keep.txt") == "keep");
    CHECK(listFolder(dir.path()) == std::vector<std::string>{"style.json"});
  }
  SUBCASE("the write fails half-way (a file size limit): the old file is intact") {
    const std::string path = dir / "style.json";
    writeFile(path, "old content\n");
    rlimit previous {};
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &previous) == 0);
    const auto previousHandler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = previous;
    small.rlim_cur = 64;
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &small) == 0);
    const std::string error = sky::saveStyleFile(sky::defaultStyle(), path);
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &previous) == 0);
    std::signal(SIGXFSZ, previousHandler);
    CHECK(error == "cannot save " + path + ": File too large");
    CHECK(readFile(path) == "old content\n");
    CHECK(listFolder(dir.path()) == std::vector<std::string>{"style.json"});
  }
  SUBCASE("a style that would not load back is not written") {
    const std::string path = dir / "style.json";
    sky::Style broken;
    broken.sun.elevationDeg = std::numeric_limits<double>::quiet_NaN();
    CHECK(sky::saveStyleFile(broken, path) ==
          "refusing to save an invalid style: " + path + ": /sun/elevationDeg: expected a number in [-90, 90], got null");
    CHECK(listFolder(dir.path()).empty());
  }
}

// Walks the schema and checks, for every key it documents, that the loader accepts the values
// the schema accepts at the bounds and refuses those just beyond, and that the schema's default
// is Style{}'s value. Also checks that the schema documents every key the saver writes.
namespace {

class SchemaAgreement {
 public:
  explicit SchemaAgreement(const json& schema)
      : schema_(schema), defaults_(sky::styleToJson(sky::Style{})) {}

  void walkObject(const json& node, const std::string& pointer, const json& base) {
    const json required = node.value("required", json::array());
    for (const auto& [key, property] : node.at("properties").items()) {
      const bool isRequired = std::find(required.begin(), required.end(), key) != required.end();
      walkProperty(property, pointer + "/" + key, base, isRequired);
    }
  }

  std::set<std::string> visited;  // leaf pointers, array indices as "*"

 private:
  const json& resolve(const json& node) const {
    if (!node.contains("$ref")) return node;
    const std::string ref = node["$ref"];
    REQUIRE(ref.rfind("#/$defs/", 0) == 0);
    return schema_.at("$defs").at(ref.substr(8));
  }

  static std::string pattern(const std::string& pointer) {
    std::string out;
    std::istringstream in(pointer.substr(1));
    std::string token;
    while (std::getline(in, token, '/')) {
      const bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
      out += "/" + (index ? std::string("*") : token);
    }
    return out;
  }

  bool accepted(const json& base, const std::string& pointer, const json& value) const {
    json doc = base;
    doc[json::json_pointer(pointer)] = value;
    const auto r = sky::parseStyle(doc.dump(), "t.json");
    INFO("setting " << pointer << " to " << value.dump() << ": " << joinLines(r.errors) << joinLines(r.warnings));
    CHECK(r.warnings.empty());
    return r.ok();
  }
  void checkAccepted(const json& base, const std::string& pointer, const json& value) const {
    INFO(pointer << " = " << value.dump() << " should load");
    CHECK(accepted(base, pointer, value));
  }
  void checkRefused(const json& base, const std::string& pointer, const json& value, const std::string& errorAt) const {
    json doc = base;
    doc[json::json_pointer(pointer)] = value;
    const auto r = sky::parseStyle(doc.dump(), "t.json");
    INFO(pointer << " = " << value.dump() << " should be refused at " << errorAt << "; got:\n" << joinLines(r.errors));
    CHECK_FALSE(r.style.has_value());
    CHECK(std::any_of(r.errors.begin(), r.errors.end(),
                      [&](const std::string& e) { return e.rfind("t.json: " + errorAt + ": ", 0) == 0; }));
  }

  void checkNumberBounds(const json& t, const json& base, const std::string& pointer, const std::string& errorAt) {
    const bool integer = t.value("type", "") == "integer";
    const double inf = std::numeric_limits<double>::infinity();
    const auto below = [&](double v) { return integer ? json(static_cast<long long>(v) - 1) : json(std::nextafter(v, -inf)); };
    const auto above = [&](double v) { return integer ? json(static_cast<long long>(v) + 1) : json(std::nextafter(v, inf)); };
    const auto exact = [&](double v) { return integer ? json(static_cast<long long>(v)) : json(v); };
    if (t.contains("minimum")) {
      checkAccepted(base, pointer, exact(t["minimum"]));
      checkRefused(base, pointer, below(t["minimum"]), errorAt);
    }
    if (t.contains("exclusiveMinimum")) {
      checkRefused(base, pointer, exact(t["exclusiveMinimum"]), errorAt);
      if (!integer) checkAccepted(base, pointer, above(t["exclusiveMinimum"]));
    }
    if (t.contains("maximum")) {
      checkAccepted(base, pointer, exact(t["maximum"]));
      checkRefused(base, pointer, above(t["maximum"]), errorAt);
    }
    CHECK_MESSAGE((t.contains("minimum") || t.contains("exclusiveMinimum")), pointer << " has no lower bound");
    CHECK_MESSAGE(t.contains("maximum"), pointer << " has no upper bound");
    if (integer) checkRefused(base, pointer, 1.5, errorAt);
    checkRefused(base, pointer, "1", errorAt);
  }

  void checkArrayLength(const json& t, const json& base, const std::string& pointer) {
    json element = json(base.at(json::json_pointer(pointer))).at(0);
    if (t.contains("maxItems")) {
      const std::size_t n = t["maxItems"];
      checkAccepted(base, pointer, json(std::vector<json>(n, element)));
      checkRefused(base, pointer, json(std::vector<json>(n + 1, element)), pointer);
    }
    if (t.contains("minItems") && t["minItems"].get<std::size_t>() > 0) {
      const std::size_t n = t["minItems"];
      checkAccepted(base, pointer, json(std::vector<json>(n, element)));
      checkRefused(base, pointer, json(std::vector<json>(n - 1, element)), pointer);
    }
  }

  void walkProperty(const json& property, const std::string& pointer, const json& base, bool required) {
    CAPTURE(pointer);
    const json& t = resolve(property);
    CHECK_MESSAGE(property.contains("description"), pointer << " has no description");
    if (property.contains("const") || t.contains("const")) {  // format, version, kind: checked elsewhere
      visited.insert(pattern(pointer));
      return;
    }
    // Keys whose absence means something of its own (the tier's samples; the ground's colour).
    const bool sampleCount = pointer == "/render/viewSamples" || pointer == "/render/lightSamples" ||
                             pointer == "/ground/albedo";
    if (!required && !sampleCount) CHECK_MESSAGE(property.contains("default"), pointer << " has no default");
    const std::string type = t.value("type", "");
    if (type == "object" && t.contains("properties")) {
      // A section's default is {}: every key in it takes its own default.
      CHECK(property.value("default", json()) == json::object());
      walkObject(t, pointer, base);
      return;
    }
    if (property.contains("default")) {
      INFO("the schema's default of " << pointer << " should be Style{}'s value");
      REQUIRE(defaults_.contains(json::json_pointer(pointer)));
      CHECK(defaults_.at(json::json_pointer(pointer)) == property["default"]);
    }
    visited.insert(pattern(pointer));
    if (type == "number" || type == "integer") {
      checkNumberBounds(t, base, pointer, pointer);
    } else if (type == "boolean") {
      checkAccepted(base, pointer, true);
      checkAccepted(base, pointer, false);
      checkRefused(base, pointer, "yes", pointer);
    } else if (type == "string" && t.contains("enum")) {
      for (const auto& value : t["enum"]) checkAccepted(base, pointer, value);
      checkRefused(base, pointer, "not-a-choice", pointer);
    } else if (type == "string") {
      checkAccepted(base, pointer, "any text");
      checkRefused(base, pointer, 1, pointer);
    } else if (type == "array" && t.at("items").contains("oneOf")) {
      walkShapes(t, pointer, base);
    } else if (type == "array" && resolve(t.at("items")).value("type", "") == "object") {
      visited.erase(pattern(pointer));
      checkArrayLength(t, base, pointer);
      walkObject(resolve(t["items"]), pointer + "/0", base);
    } else if (type == "array") {  // colours: three bounded numbers
      const json& items = t.at("items");
      const json::json_pointer at(pointer);
      json values = base.contains(at) ? base.at(at) : defaults_.contains(at) ? defaults_.at(at) : json::array({0.5, 0.5, 0.5});
      json withBase = base;
      withBase[json::json_pointer(pointer)] = values;
      checkArrayLength(t, withBase, pointer);
      checkNumberBounds(items, withBase, pointer + "/0", pointer + "/0");
    } else if (type == "object") {  // extras: free
      checkAccepted(base, pointer, json{{"anything", json::array({1, "two", json::object()})}});
      checkRefused(base, pointer, json::array(), pointer);
    } else {
      FAIL("the schema walker does not know the type of " << pointer);
    }
  }

  // Each shape kind is walked with a valid shape of that kind in place.
  void walkShapes(const json& t, const std::string& pointer, const json& base) {
    visited.erase(pattern(pointer));
    for (const auto& branchRef : t["items"]["oneOf"]) {
      const json& branch = resolve(branchRef);
      const std::string kind = branch["properties"]["kind"]["const"];
      // Three points: enough for every kind, closed splines included.
      json shape = {{"kind", kind}, {"points", json::array()}};
      for (std::size_t i = 0; i < 3; ++i) shape["points"].push_back({{"azimuthDeg", 5.0 * double(i)}, {"elevationDeg", 20.0}});
      json withShape = base;
      withShape[json::json_pointer(pointer)] = json::array({shape});
      checkArrayLength(t, withShape, pointer);
      // Defaults of a shape's keys are CloudShape{}'s.
      sky::Style withDefaultShape;
      withDefaultShape.clouds.shapes.resize(1);
      withDefaultShape.clouds.shapes[0].kind = kind == "spline" ? sky::CloudShapeKind::Spline : sky::CloudShapeKind::Points;
      const json styleDefaults = defaults_;
      defaults_ = sky::styleToJson(withDefaultShape);
      walkObject(branch, pointer + "/0", withShape);
      defaults_ = styleDefaults;
    }
  }

  const json& schema_;
  json defaults_;  // Style{} in canonical form
};

void collectLeaves(const json& node, const std::string& pointer, std::set<std::string>& out) {
  const bool container = node.is_object() || (node.is_array() && !node.empty() && node[0].is_structured());
  if (!container || pointer == "/extras") {
    out.insert(pointer);
    return;
  }
  if (node.is_object()) {
    for (const auto& [key, value] : node.items()) collectLeaves(value, pointer + "/" + key, out);
  } else {
    for (const auto& element : node) collectLeaves(element, pointer + "/*", out);
  }
}

}  // namespace

TEST_CASE("style: the schema and the loader agree on every key, range, choice and default") {
  const json schema = json::parse(readFile(kStylesDir / kSchemaFile));
  CHECK(schema["$schema"] == "https://json-schema.org/draft/2020-12/schema");
  CHECK(schema["required"] == json::array({"format", "version"}));
  CHECK(schema["properties"]["version"]["const"] == sky::kStyleFormatVersion);
  CHECK(schema["properties"]["format"]["const"] == sky::kStyleFormatName);

  SchemaAgreement agreement(schema);
  agreement.walkObject(schema, "", json{{"format", "aoas-style"}, {"version", 1}});

  // Every key the saver writes (both shape kinds and the optional sample counts included).
  sky::Style full;
  full.render.viewSamples = 32;
  full.render.lightSamples = 8;
  full.ground.albedo = sky::Rgb{0.3, 0.3, 0.3};
  full.clouds.shapes.push_back({sky::CloudShapeKind::Points, {{0.0, 20.0}}});
  full.clouds.shapes.push_back({sky::CloudShapeKind::Spline, {{0.0, 20.0}, {5.0, 20.0}}});
  std::set<std::string> written;
  collectLeaves(json(sky::styleToJson(full)), "", written);
  CHECK(joinLines({written.begin(), written.end()}) == joinLines({agreement.visited.begin(), agreement.visited.end()}));
}

}  // TEST_SUITE

// The field table (style_fields.h) is the one list of the style's keys, ranges and units: the
// schema and the docs' key tables are checked against it here, the loader and the saver walk it.
namespace {

// The schema node of a pointer into the style ("/clouds/layer/baseKm"), $refs resolved.
const json* schemaNode(const json& schema, std::string_view pointer) {
  const auto resolve = [&](const json& node) -> const json& {
    if (!node.contains("$ref")) return node;
    return schema.at("$defs").at(node["$ref"].get<std::string>().substr(8));
  };
  const json* node = &schema;
  const auto tokens = sky::splitJsonPointer(std::string(pointer));
  REQUIRE(tokens);
  for (const std::string& token : *tokens) {
    const json& here = resolve(*node);
    if (!here.contains("properties") || !here["properties"].contains(token)) return nullptr;
    node = &here["properties"][token];
  }
  return &resolve(*node);
}

void checkSchemaRange(const json& node, const sky::FieldRange& range, bool integer) {
  CHECK(node.value("type", "") == (integer ? "integer" : "number"));
  if (range.loOpen) {
    CHECK(node.value("exclusiveMinimum", json()) == json(range.lo));
    CHECK_FALSE(node.contains("minimum"));
  } else {
    CHECK(node.value("minimum", json()) == json(range.lo));
  }
  CHECK(node.value("maximum", json()) == json(range.hi));
  CHECK_FALSE(range.hiOpen);  // the schema has no exclusive maxima
}

template <typename Root>
void checkFieldAgainstSchema(const json& schema, const sky::Field<Root>& field, std::string_view prefix) {
  const std::string pointer = std::string(prefix) + std::string(field.pointer);
  CAPTURE(pointer);
  const json* node = schemaNode(schema, pointer);
  REQUIRE_MESSAGE(node, pointer << " is not in the schema");
  std::visit(
      [&](auto accessor) {
        using T = std::remove_reference_t<decltype(accessor(std::declval<Root&>()))>;
        if constexpr (std::is_same_v<T, double>) {
          checkSchemaRange(*node, field.range, false);
        } else if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
          checkSchemaRange(*node, field.range, true);
        } else if constexpr (std::is_same_v<T, std::optional<int>>) {
          checkSchemaRange(*node, field.range, true);
        } else if constexpr (std::is_same_v<T, sky::Rgb> || std::is_same_v<T, std::optional<sky::Rgb>>) {
          CHECK(node->value("type", "") == "array");
          CHECK(node->value("minItems", 0) == 3);
          CHECK(node->value("maxItems", 0) == 3);
          checkSchemaRange(node->at("items"), field.range, false);
        } else if constexpr (std::is_same_v<T, bool>) {
          CHECK(node->value("type", "") == "boolean");
        } else if constexpr (std::is_enum_v<T>) {
          json names = json::array();
          for (const auto& n : sky::enumNames(T{})) names.push_back(n.name);
          CHECK(node->at("enum") == names);
        } else if constexpr (std::is_same_v<T, std::string>) {
          CHECK(node->value("type", "") == "string");
        } else {
          CHECK((node->value("type", "") == "array" || node->value("type", "") == "object"));
        }
      },
      field.access);
}

// Every "| `key` | type | unit | range | default | ... |" row of docs/style-format.md, by the
// pointer it documents (a shape's keys as "/clouds/shapes/*/key").
struct DocsRow {
  std::string unit, range, defaultValue;
};
std::map<std::string, DocsRow> docsKeyRows(const std::string& text) {
  std::map<std::string, DocsRow> rows;
  std::istringstream in(text);
  std::string line, section;
  const auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(' '), e = s.find_last_not_of(' ');
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  while (std::getline(in, line)) {
    if (line.rfind("### `", 0) == 0) {
      section = line.substr(5, line.find('`', 5) - 5);
      std::replace(section.begin(), section.end(), '.', '/');
      if (section == "clouds/shapes") section += "/*";
      continue;
    }
    if (line.rfind("## ", 0) == 0) section.clear();
    if (section.empty() || line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        cells.push_back(trim(cell));
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    if (cells.size() < 6) continue;
    std::string key = cells[0].substr(1, cells[0].size() - 2);
    std::replace(key.begin(), key.end(), '.', '/');
    rows["/" + section + "/" + key] = {cells[2], cells[3], cells[4]};
  }
  return rows;
}

template <typename Root>
void checkFieldAgainstDocs(const std::map<std::string, DocsRow>& rows, const sky::Field<Root>& field,
                           std::string_view prefix, const json& defaults) {
  const std::string pointer = std::string(prefix) + std::string(field.pointer);
  CAPTURE(pointer);
  const auto row = rows.find(pointer);
  REQUIRE_MESSAGE(row != rows.end(), pointer << " has no row in docs/style-format.md");
  const DocsRow& r = row->second;
  CHECK(r.unit == (field.unit.empty() ? std::string("—") : std::string(field.unit)));
  std::visit(
      [&](auto accessor) {
        using T = std::remove_reference_t<decltype(accessor(std::declval<Root&>()))>;
        if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<int>> ||
                      (std::is_integral_v<T> && !std::is_same_v<T, bool>)) {
          CHECK(r.range == field.range.text());
        } else if constexpr (std::is_same_v<T, sky::Rgb> || std::is_same_v<T, std::optional<sky::Rgb>>) {
          CHECK(r.range == "3 × " + field.range.text());
        } else if constexpr (std::is_enum_v<T>) {
          for (const auto& n : sky::enumNames(T{}))
            CHECK_MESSAGE(r.range.find(std::string("\"") + n.name + "\"") != std::string::npos, n.name);
        }
      },
      field.access);
  // A default the docs write as JSON is the saver's value of a default style.
  std::string shown = r.defaultValue;
  shown.erase(std::remove(shown.begin(), shown.end(), '`'), shown.end());
  const json parsed = json::parse(shown, nullptr, false);
  const json::json_pointer at(std::string(field.pointer));
  if (!parsed.is_discarded() && defaults.contains(at)) CHECK(defaults.at(at) == parsed);
}

}  // namespace

TEST_CASE("style fields: the schema and the docs' key tables agree with the field table") {
  const json schema = json::parse(readFile(kStylesDir / kSchemaFile));
  const auto rows = docsKeyRows(readFile(kSourceDir / "docs" / "style-format.md"));
  const json defaults = sky::styleToJson(sky::Style{});
  std::set<std::string> documented;
  for (const sky::StyleField& field : sky::kStyleFields) {
    checkFieldAgainstSchema(schema, field, "");
    const bool rootKey = field.pointer.rfind('/') == 0;  // name, description, extras: the top table
    if (!rootKey) checkFieldAgainstDocs(rows, field, "", defaults);
    documented.insert(std::string(field.pointer));
  }
  for (const bool spline : {false, true}) {
    sky::Style withShape;
    withShape.clouds.shapes.push_back({spline ? sky::CloudShapeKind::Spline : sky::CloudShapeKind::Points, {{0.0, 20.0}}});
    const json shapeDefaults = sky::styleToJson(withShape).at("clouds").at("shapes").at(0);
    for (const sky::ShapeField& field : sky::kShapeFields) {
      // The other kind's keys; and the kind, one constant per branch of the schema (its walk checks it).
      if (field.key() == "kind" || !shapeDefaults.contains(field.key())) continue;
      checkFieldAgainstSchema(schema["$defs"][spline ? "splineShape" : "pointsShape"], field, "");
      checkFieldAgainstDocs(rows, field, "/clouds/shapes/*", shapeDefaults);
    }
  }
  for (const sky::PointField& field : sky::kPointFields) checkFieldAgainstSchema(schema["$defs"]["skyPoint"], field, "");
  // No documented key that the table lacks.
  for (const auto& entry : rows) {
    const std::string& pointer = entry.first;
    if (pointer.rfind("/clouds/shapes/*/", 0) == 0) continue;
    CHECK_MESSAGE(documented.count(pointer), pointer << " is documented but not a style field");
  }
}

TEST_CASE("style fields: each section's fields are contiguous, in the saver's order") {
  // The loader reads a section's keys in one pass: a section split in two would be read twice.
  std::set<std::string> open, left;
  for (const sky::StyleField& field : sky::kStyleFields) {
    const std::string pointer(field.pointer);
    std::set<std::string> ancestors;
    for (std::size_t slash = pointer.find('/', 1); slash != std::string::npos; slash = pointer.find('/', slash + 1))
      ancestors.insert(pointer.substr(0, slash));
    for (const std::string& section : ancestors) CHECK_MESSAGE(!left.count(section), section << " is split by " << pointer);
    for (const std::string& section : open)
      if (!ancestors.count(section)) left.insert(section);
    open = ancestors;
  }
  // The saver writes the table's order.
  const nlohmann::ordered_json saved = sky::styleToJson(sky::Style{});
  std::vector<std::string> written;
  for (const auto& [key, value] : saved.items()) written.push_back(key);
  std::vector<std::string> fromTable{"format", "version"};
  for (const sky::StyleField& field : sky::kStyleFields) {
    const std::string top(field.pointer.substr(1, field.pointer.find('/', 1) - 1));
    if (fromTable.back() != top) fromTable.push_back(top);
  }
  CHECK(written == fromTable);
  CHECK(saved.at("render").size() == 5);  // the sample counts are absent: the tier's defaults
}

TEST_CASE("style fields: an azimuth's control shows the file's angle as the same direction within one turn") {
  const sky::FieldUi& sun = sky::styleField("/sun/azimuthDeg").ui;
  CHECK(sun.wrapsAround);
  CHECK(sky::shownValue(sun, 200.0) == doctest::Approx(-160.0));
  CHECK(sky::shownValue(sun, -200.0) == doctest::Approx(160.0));
  CHECK(sky::shownValue(sun, 360.0) == doctest::Approx(0.0));
  CHECK(sky::shownValue(sun, 45.0) == 45.0);
  CHECK(sky::shownValue(sun, 180.0) == 180.0);
  CHECK(sky::shownValue(sun, -180.0) == -180.0);
  // Every value the loader accepts is shown inside the slider's span, as the same direction.
  for (double v = -360.0; v <= 360.0; v += 7.5) {
    const double shown = sky::shownValue(sun, v);
    CHECK(shown >= sun.min);
    CHECK(shown <= sun.max);
    CHECK(std::cos(shown * 0.017453292519943295) == doctest::Approx(std::cos(v * 0.017453292519943295)).epsilon(1e-12));
    CHECK(std::sin(shown * 0.017453292519943295) == doctest::Approx(std::sin(v * 0.017453292519943295)).epsilon(1e-12));
  }
  CHECK(sky::styleField("/clouds/windDeg").ui.wrapsAround);
  // Other fields show their values as they are.
  CHECK(sky::shownValue(sky::styleField("/sun/elevationDeg").ui, 200.0) == 200.0);
}

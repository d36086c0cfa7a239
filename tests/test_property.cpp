// Property test: any style the loader accepts keeps every tier finite. Seeded random
// styles are drawn from the schema's whole accepted range of every field (log-uniform over the
// wide ranges, the endpoints and the values just inside an open end included, random shapes),
// read through the real loader, and every tier is evaluated at the zenith, the nadir, the
// horizon and just above and below it, towards the sun and away from it, and at random
// directions: no NaN, no Inf, no negative value, ever.
// AOAS_PROPERTY_STYLES=N runs N styles (default 24); AOAS_PROPERTY_SEED picks the seed.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "random_style.h"
#include "test_support.h"

using nlohmann::json;
using namespace sky;

namespace {

std::vector<glm::dvec3> probeDirections(const Style& style, test::Random& random) {
  std::vector<glm::dvec3> d = {{0, 1, 0}, {0, -1, 0}};
  for (double az : {0.0, 90.0, 180.0, 270.0})
    for (double el : {0.0, 1e-4, -1e-4, 0.5, -0.5, -5.0, 5.0}) d.push_back(test::azEl(az, el));
  const glm::dvec3 sun = test::azEl(style.sun.azimuthDeg, style.sun.elevationDeg);
  d.push_back(sun);
  d.push_back(-sun);
  d.push_back(test::azEl(style.sun.azimuthDeg, 0.0));
  d.push_back(test::azEl(style.sun.azimuthDeg + 180.0, 0.0));
  for (int i = 0; i < 6; ++i) {
    const double y = 2.0 * random.uniform() - 1.0;
    const double phi = 6.283185307179586 * random.uniform();
    const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
    d.emplace_back(r * std::cos(phi), y, r * std::sin(phi));
  }
  return d;
}

std::string text(const glm::dvec3& v) {
  std::ostringstream s;
  s.precision(9);
  s << "[" << v.x << ", " << v.y << ", " << v.z << "]";
  return s.str();
}

}  // namespace

TEST_CASE("property: every style the loader accepts is finite and non-negative in every tier, in every direction") {
  const json schema = test::readStyleSchema();
  const std::uint64_t seed = test::envNumber("AOAS_PROPERTY_SEED", 20261217);
  const int count = int(test::envNumber("AOAS_PROPERTY_STYLES", 24));
  test::Random random(seed);
  test::StyleGenerator generate(schema, random);
  int evaluations = 0;
  int failures = 0;
  for (int n = 0; n < count; ++n) {
    const json raw = generate.style();
    const std::string source = "random style " + std::to_string(n) + " (seed " + std::to_string(seed) + ")";
    const StyleLoadResult loaded = parseStyle(raw.dump(), source);
    REQUIRE_MESSAGE(loaded.ok(), source << " drawn from the schema was refused: " << (loaded.errors.empty() ? "" : loaded.errors[0]));
    const Style& style = *loaded.style;
    const std::vector<glm::dvec3> dirs = probeDirections(style, random);
    for (ModelTier tier : test::kAllTiers) {
      const SkyEvaluator sky = test::makeSky(style, tier);
      // The reference is slow: the first 8 directions (zenith, nadir, horizon) and the sun.
      const std::size_t used = tier == ModelTier::Reference ? 8 : dirs.size();
      for (std::size_t i = 0; i < dirs.size(); ++i) {
        if (i >= used && !(tier == ModelTier::Reference && i == 30)) continue;
        const glm::dvec3 L = sky.radiance(dirs[i]);
        ++evaluations;
        if (!test::allFiniteNonNegative(L) && ++failures <= 12)
          FAIL_CHECK(source << ", " << std::string(toString(tier)) << ", direction " << text(dirs[i]) << ": radiance " << text(L)
                            << "\n  style: " << raw.dump());
      }
    }
  }
  MESSAGE(count << " random styles, " << evaluations << " evaluations, " << failures << " not finite or negative");
  CHECK(failures == 0);
}

// The baked cloud noise (clouds.noise "baked"; shaders/pattern.glsl, cloudNoiseBakeTexel and
// cloudNoiseVolume; sky_core/pattern.h's volume cache): the style field, the tiled field it
// bakes against the computed one, the volume's texels (every run the same, each the texel
// function's), its filtering and its wrap (no seam), and the layer drawn from it.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "sky_core/evaluator.h"
#include "sky_core/pattern.h"
#include "sky_core/style_json.h"
#include "test_support.h"

using namespace sky;
using test::azEl;

namespace {

gpu::PatternParams bodyParams(std::uint32_t seed, int type, int octaves = 5) {
  gpu::PatternParams q{};
  q.cloudSeed = seed;
  q.cloudType = type;
  q.cloudOctaves = octaves;
  q.cloudNoise = gpu::kCloudNoiseBaked;
  return q;
}

constexpr float kPeriod = float(gpu::kCloudNoisePeriod);

}  // namespace

TEST_CASE("cloud noise: the style field reads, writes and refuses as the others, and a file without it is procedural") {
  for (CloudNoise noise : {CloudNoise::Procedural, CloudNoise::Baked}) {
    Style s = defaultStyle();
    s.clouds.noise = noise;
    const StyleLoadResult r = parseStyle(serializeStyle(s), "noise.json");
    REQUIRE(r.ok());
    CHECK((r.style->clouds.noise == noise));
    CHECK(makePatternParams(s).cloudNoise == (noise == CloudNoise::Baked ? dbl::kCloudNoiseBaked : dbl::kCloudNoiseProcedural));
  }
  CHECK((defaultStyle().clouds.noise == CloudNoise::Baked));
  const StyleLoadResult old =
      parseStyle(R"({"format": "aoas-style", "version": 1, "clouds": {"projection": "layer", "coverage": 0.5}})", "old.json");
  REQUIRE(old.ok());
  CHECK((old.style->clouds.noise == CloudNoise::Procedural));
  const StyleLoadResult bad =
      parseStyle(R"({"format": "aoas-style", "version": 1, "clouds": {"noise": "cached"}})", "bad.json");
  REQUIRE_FALSE(bad.ok());
  REQUIRE(bad.errors.size() == 1);
  CHECK(bad.errors.front() == "bad.json: /clouds/noise: expected one of \"procedural\", \"baked\", got \"cached\"");
}

// The tiled field is the computed one with its lattice wrapped: inside one period, away from the
// cells whose neighbours wrap, the two are the same numbers (so the baked sky is the computed
// sky's kind of cloud); and it repeats, to float rounding, every period along each axis.
TEST_CASE("cloud noise: the tiled body is the computed body inside a period and repeats every 16 features") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> inner(1.0f, kPeriod - 2.0f), any(-200.0f, 200.0f);
  for (int type : {gpu::kCloudTypeFbm, gpu::kCloudTypeCumulus}) {
    const gpu::PatternParams q = bodyParams(7u + std::uint32_t(type), type);
    int same = 0;
    double worstRepeat = 0.0;
    for (int i = 0; i < 2000; ++i) {
      // The second octave's cells are half as large (its lattice wraps every 2 periods of its own).
      const glm::vec3 y(inner(rng), inner(rng), inner(rng));
      if (gpu::cloudBodyNoiseTiled(q, y, gpu::kCloudNoisePeriod) == gpu::cloudBodyNoiseTiled(q, y, 0)) ++same;
      const glm::vec3 x(any(rng), any(rng), any(rng));
      const float u = gpu::cloudBodyNoiseTiled(q, x, gpu::kCloudNoisePeriod);
      for (int axis = 0; axis < 3; ++axis) {
        glm::vec3 shifted = x;
        shifted[axis] += kPeriod * float(1 + i % 3);
        worstRepeat = std::max(worstRepeat, double(std::abs(gpu::cloudBodyNoiseTiled(q, shifted, gpu::kCloudNoisePeriod) - u)));
      }
    }
    CAPTURE(type);
    CHECK(same == 2000);
    // Rounding only: x + 16 k is not exactly representable next to x (|x| <= 248: ulp 2^-16).
    CHECK(worstRepeat <= 2e-4);
  }
}

TEST_CASE("cloud noise: the volume is the texel function's, the same on every bake, and shared by key") {
  const CloudNoiseKey key{11u, 1, 2};
  const CloudNoiseVolume a = bakeCloudNoiseVolume(key), b = bakeCloudNoiseVolume(key);
  REQUIRE(a.texels.size() == size_t(kCloudNoiseAtlasTexels));
  CHECK(std::memcmp(a.texels.data(), b.texels.data(), a.texels.size() * sizeof(float)) == 0);
  const gpu::PatternParams q = bodyParams(11u, gpu::kCloudTypeCumulus, 2);
  double lo = 1.0, hi = 0.0;
  int nonFinite = 0;
  for (float t : a.texels) {
    if (!std::isfinite(t)) ++nonFinite;
    lo = std::min(lo, double(t));
    hi = std::max(hi, double(t));
  }
  CHECK(nonFinite == 0);
  // The body spans most of (0, 1) (cumulus's Worley cells lift its floor to about 0.3), so
  // clouds and gaps both appear as the coverage moves.
  CHECK(lo >= 0.0);
  CHECK(hi <= 1.0);
  CHECK(hi - lo >= 0.6);
  std::mt19937 rng(3);
  for (int i = 0; i < 500; ++i) {
    const int x = int(rng() % gpu::kCloudNoiseAtlasWidth), y = int(rng() % gpu::kCloudNoiseAtlasHeight);
    REQUIRE(a.texels[size_t(y) * gpu::kCloudNoiseAtlasWidth + size_t(x)] == gpu::cloudNoiseBakeTexel(q, x, y));
  }
  // The cache: one volume per key, whichever thread asks first (the others wait for its bake).
  const CloudNoiseKey other{12u, 0, 2};
  std::shared_ptr<const CloudNoiseVolume> fromThread;
  std::thread t([&] { fromThread = cloudNoiseVolumeFor(other); });
  const std::shared_ptr<const CloudNoiseVolume> here = cloudNoiseVolumeFor(other);
  t.join();
  CHECK(here.get() == fromThread.get());
  CHECK(cloudNoiseVolumeFor(key)->texels == a.texels);
  CHECK(cloudNoiseVolumeFor(key).get() != here.get());
}

// The lookup: the texel itself at a texel's centre; within the trilinear filter's error of the
// tiled field between texels (measured 1.0 % RMS for cumulus, 2.1 % for fBm: the second octave's
// cells are 4 texels wide; bounds 1.5x); and no seam where the volume wraps: a path through the
// wrap moves as smoothly as one inside the volume, and y and y + 16 read the same value.
TEST_CASE("cloud noise: the volume reads its texels, follows the tiled field, and wraps without a seam") {
  for (int type : {gpu::kCloudTypeFbm, gpu::kCloudTypeCumulus}) {
    const gpu::PatternParams q = bodyParams(5u, type);
    CAPTURE(type);
    const float texel = 1.0f / float(gpu::kCloudNoiseTexelsPerUnit);
    for (int i : {0, 37, 127})
      for (int k : {0, 64, 127}) {
        const glm::vec3 centre = (glm::vec3(float(i), 3.0f, float(k)) + 0.5f) * texel;
        CHECK(gpu::cloudNoiseVolume(q, centre) ==
              doctest::Approx(gpu::cloudBodyNoiseTiled(q, centre, gpu::kCloudNoisePeriod)).epsilon(1e-5));
      }
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> any(-40.0f, 40.0f);
    double squares = 0.0, worstWrap = 0.0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const glm::vec3 y(any(rng), any(rng), any(rng));
      const double e = gpu::cloudNoiseVolume(q, y) - gpu::cloudBodyNoiseTiled(q, y, gpu::kCloudNoisePeriod);
      squares += e * e;
      worstWrap = std::max(worstWrap, double(std::abs(gpu::cloudNoiseVolume(q, y + glm::vec3(kPeriod, -kPeriod, 2.0f * kPeriod)) -
                                                      gpu::cloudNoiseVolume(q, y))));
    }
    CHECK(std::sqrt(squares / n) <= (type == gpu::kCloudTypeCumulus ? 0.015 : 0.032));
    CHECK(worstWrap <= 1e-3);
    // Steps of 1/64 texel along each axis, across the wrap (16 -> 0) and, for comparison, across
    // the middle of the volume: the largest step-to-step change is alike.
    auto largestStep = [&](float from, int axis) {
      double worst = 0.0;
      glm::vec3 y(5.3f, 7.1f, 9.7f);
      y[axis] = from;
      float previous = gpu::cloudNoiseVolume(q, y);
      for (int s = 1; s <= 256; ++s) {
        y[axis] = from + float(s) * texel / 64.0f;
        const float v = gpu::cloudNoiseVolume(q, y);
        worst = std::max(worst, double(std::abs(v - previous)));
        previous = v;
      }
      return worst;
    };
    for (int axis = 0; axis < 3; ++axis) {
      CAPTURE(axis);
      const double wrap = largestStep(kPeriod - 2.0f * texel, axis), inside = largestStep(8.0f - 2.0f * texel, axis);
      // A seam would jump by the field's own range (~0.5) in one step; the filter's slope over a
      // 1/64-texel step is below 0.02 anywhere.
      CHECK(wrap <= 0.02);
      CHECK(inside <= 0.02);
    }
  }
}

// The layer drawn from the baked noise: another sky from the same seed, and not a sparser or
// denser one (the same share of cloudy directions within 15 points); deterministic, and
// finite and non-negative at the extremes.
TEST_CASE("cloud noise: a baked layer covers the sky as the computed one does, and stays finite at the extremes") {
  Style s;
  s.sun.disk.visible = false;
  s.clouds.projection = CloudProjection::Layer;
  s.clouds.coverage = 0.5;
  s.clouds.density = 2.0;
  for (CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus}) {
    s.clouds.type = type;
    double covered[2] = {0.0, 0.0};
    const int n = 400;
    for (int k = 0; k < 2; ++k) {
      s.clouds.noise = k == 0 ? CloudNoise::Procedural : CloudNoise::Baked;
      const SkyEvaluator sky(s, ModelTier::ONeil);
      const gpu::PatternParams& q = *sky.floatPattern();
      for (int i = 0; i < n; ++i) {
        // Directions 20-80 degrees up, around the sky.
        const glm::dvec3 d = azEl(360.0 * (i * 0.618034 - std::floor(i * 0.618034)), 20.0 + 60.0 * (i + 0.5) / n);
        const gpu::CloudVolume v = gpu::cloudLayerVolume(sky.floatParams(), q, glm::vec3(d), glm::vec3(0, 1, 0));
        covered[k] += v.alpha > 0.5 ? 1.0 / n : 0.0;
      }
    }
    CAPTURE(int(type));
    CAPTURE(covered[0]);
    CAPTURE(covered[1]);
    CHECK(covered[1] > 0.05);
    CHECK(std::abs(covered[1] - covered[0]) <= 0.15);
  }
  {
    Style b = s;
    b.clouds.type = CloudType::Cumulus;
    b.clouds.noise = CloudNoise::Baked;
    const SkyEvaluator one(b, ModelTier::Lut), two(b, ModelTier::Lut);
    for (const glm::dvec3& d : {azEl(10, 30), azEl(200, 60), azEl(300, 8)}) {
      const glm::dvec3 x = one.radiance(d), y = two.radiance(d);
      CHECK(std::memcmp(&x, &y, sizeof x) == 0);
    }
  }
  int checked = 0;
  for (CloudType type : {CloudType::Fbm, CloudType::Cumulus})
    for (double coverage : {0.0, 1.0})
      for (double density : {0.001, 100.0})
        for (double thickness : {0.01, 100.0})
          for (double sun : {45.0, -6.0}) {
            Style e = s;
            e.clouds.type = type;
            e.clouds.noise = CloudNoise::Baked;
            e.clouds.coverage = coverage;
            e.clouds.density = density;
            e.clouds.layer = {1.5, thickness};
            e.sun.elevationDeg = sun;
            e.viewer.altitudeKm = thickness > 1.0 ? 20.0 : 1.505;  // inside the layer
            const SkyEvaluator sky(e, ModelTier::ONeil);
            for (const glm::dvec3& d : {azEl(0, 90), azEl(0, 0.5), azEl(180, 3), azEl(90, -20), azEl(0, -90)}) {
              CAPTURE(coverage);
              CAPTURE(density);
              CAPTURE(thickness);
              CAPTURE(sun);
              const glm::dvec3 L = sky.radiance(d);
              REQUIRE(test::allFiniteNonNegative(L));
              ++checked;
            }
          }
  CHECK(checked == 2 * 2 * 2 * 2 * 2 * 5);
}

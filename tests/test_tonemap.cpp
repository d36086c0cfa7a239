// Tone mapping (previews and LDR files only): operators, sRGB, exposure extremes.
#include <doctest/doctest.h>

#include <limits>

#include "test_support.h"

using namespace sky;

TEST_CASE("sRGB encoding matches the standard's piecewise curve") {
  CHECK(dbl::srgbEncode(0.0) == 0.0);
  CHECK(dbl::srgbEncode(1.0) == doctest::Approx(1.0));
  CHECK(dbl::srgbEncode(0.0031308) == doctest::Approx(0.0031308 * 12.92));
  CHECK(dbl::srgbEncode(0.5) == doctest::Approx(0.7353569830524495));
  CHECK(dbl::srgbEncode(0.18) == doctest::Approx(0.4613561295004348));
}

TEST_CASE("operators: exposure curve, Reinhard, ACES fit, linear") {
  CHECK(dbl::toneCurve(1.0, dbl::kToneExposure) == doctest::Approx(1.0 - std::exp(-1.0)));
  CHECK(dbl::toneCurve(1.0, dbl::kToneReinhard) == doctest::Approx(0.5));
  CHECK(dbl::toneCurve(0.5, dbl::kToneLinear) == doctest::Approx(0.5));
  CHECK(dbl::toneCurve(7.0, dbl::kToneLinear) == 1.0);
  // Narkowicz's ACES fit: f(1) = (2.51 + 0.03) / (2.43 + 0.59 + 0.14).
  CHECK(dbl::toneCurve(1.0, dbl::kToneAces) == doctest::Approx(2.54 / 3.16));
  for (int op : {dbl::kToneExposure, dbl::kToneReinhard, dbl::kToneAces, dbl::kToneLinear}) {
    double last = -1.0;
    for (double x : {0.0, 0.01, 0.1, 1.0, 10.0, 1e3, 1e9}) {
      const double y = dbl::toneCurve(x, op);
      CHECK(y >= last);  // monotone
      CHECK(y <= 1.0);
      last = y;
    }
  }
}

TEST_CASE("exposure 0 and 1e6, NaN, Inf and negative radiance never reach a pixel") {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  for (int op : {gpu::kToneExposure, gpu::kToneReinhard, gpu::kToneAces, gpu::kToneLinear}) {
    CAPTURE(op);
    CHECK(gpu::tonemapToSrgb(glm::vec3(3.0f), 0.0f, op) == glm::vec3(0.0f));
    const glm::vec3 bright = gpu::tonemapToSrgb(glm::vec3(0.2f, 0.5f, 1.0f), 1e6f, op);
    for (int c = 0; c < 3; ++c) CHECK(bright[c] == doctest::Approx(1.0f));
    const glm::vec3 odd = gpu::tonemapToSrgb(glm::vec3(nan, inf, -5.0f), 1.0f, op);
    CHECK(odd.x == 0.0f);
    CHECK(odd.y == doctest::Approx(1.0f));
    CHECK(odd.z == 0.0f);
    CHECK(gpu::tonemapToSrgb(glm::vec3(inf), 0.0f, op) == glm::vec3(0.0f));  // inf * 0
  }
}

// The previews' sRGB (AOAS_FAST_SRGB, tonemap.glsl): compiled here as the GPU preview compiles it,
// in float, and held to a quarter of an 8-bit step of the standard's curve everywhere in [0, 1].
namespace fast_srgb {
using namespace glm;
using sky::gpu::kToneAces, sky::gpu::kToneLinear, sky::gpu::kToneReinhard;
using Real = float;
using Real2 = glm::vec2;
using Real3 = glm::vec3;
#define AOAS_FAST_SRGB 1
#undef AOAS_TONEMAP_GLSL
#include "tonemap.glsl"
#undef AOAS_FAST_SRGB
}  // namespace fast_srgb

TEST_CASE("the previews' sRGB fit is within a quarter of an 8-bit step of the curve") {
  double worst = 0.0;
  for (int i = 0; i <= 100000; ++i) {
    const double c = double(i) / 100000.0;
    worst = std::max(worst, std::abs(double(fast_srgb::srgbEncode(float(c))) - dbl::srgbEncode(c)));
  }
  MESSAGE("fast sRGB: largest difference " << worst * 255.0 << " of an 8-bit step");
  CHECK(worst * 255.0 <= 0.25);
  CHECK(fast_srgb::srgbEncode(0.0f) == 0.0f);
  CHECK(fast_srgb::srgbEncode(2.0f) == doctest::Approx(1.0).epsilon(1e-3));
}

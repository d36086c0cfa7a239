// The sky's light as 9 spherical-harmonic coefficients per channel, for engine lighting: the
// projection of the exported radiance onto the real SH basis up to l = 2 in three.js's
// SphericalHarmonics3 form (its order and basis constants; its LightProbe takes them as they
// are and applies the irradiance convolution itself), in the style frame (three.js's world
// axes), integrated over the exported texels with their exact solid angles.
#pragma once

#include <array>

#include <glm/glm.hpp>

#include "sky_core/camera.h"
#include "sky_export/image_io.h"

namespace sky {

struct ShAccumulator {
  std::array<glm::dvec3, 9> coefficients{};  // sum of L Y_i dOmega
  double solidAngle = 0.0;                   // sum of dOmega (4 pi for a whole sphere)
};

// three.js's SphericalHarmonics3.getBasisAt for unit d.
std::array<double, 9> shBasis(const glm::dvec3& d);

// The exact solid angle of the square-view texel [u0, u1] x [v0, v1] (u, v in [-1, 1] on the
// plane at distance 1).
double texelSolidAngle(double u0, double v0, double u1, double v1);

// Adds a square view (a cube face: projection.glsl's faceDirection texel centres) or a 2:1
// panorama (equirectDirection after `yaw`) to the sums.
void accumulateSh(ShAccumulator& acc, const RgbImage& face, const ViewBasis& basis);
void accumulateShEquirect(ShAccumulator& acc, const RgbImage& panorama, double yaw);

}  // namespace sky

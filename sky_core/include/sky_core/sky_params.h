// Artist units (Style) -> the model's parameters (SkyParams). Small pure functions, each
// tested on its own (tests/test_sky_params.cpp).
#pragma once

#include <glm/glm.hpp>

#include "sky_core/model.h"
#include "sky_core/style.h"

namespace sky {

// Unit direction for an azimuth/elevation in degrees, in the style frame: right-handed,
// +Y up, azimuth 0 = -Z (forward), 90 = +X, elevation positive above the horizon.
glm::dvec3 directionFromAzimuthElevation(double azimuthDeg, double elevationDeg);

// O'Neil's coefficients in his equivalent planet (R' = 40 T, top = 41 T, H' = T/4, all km)
// chosen so that the vertical optical depth from the ground, as his scale function
// computes it, equals the physical one per channel.
struct OneilCoefficients {
  glm::dvec3 rayleigh;        // scattering = extinction
  glm::dvec3 mieScattering;
  glm::dvec3 extinction;      // Rayleigh + Mie extinction + ozone
};
OneilCoefficients oneilCoefficients(const Style& style);

// Vertical optical depth from the ground to the top of a physical atmosphere, per channel.
glm::dvec3 verticalOpticalDepth(const Style& style);

// The model's parameters for a style and a tier (Reference uses the integrated layout).
// groundAmbient is left 0; SkyEvaluator fills it from the tier's own zenith radiance.
dbl::SkyParams makeSkyParams(const Style& style, ModelTier tier);
gpu::SkyParams toFloat(const dbl::SkyParams& p);

// The model's id (kTone*) of a tone-mapping operator.
int toneOperatorId(ToneOperator op);

}  // namespace sky

// The hue controls: a scattering (or absorption) coefficient per km shown to the artist as a
// colour and a strength. The colour is the coefficient normalised so that its largest channel
// is 1; the strength is that largest channel, in 1/km. Small pure functions, tested without a
// window (tests/test_editor.cpp); the editor's hue panel shows them.
#pragma once

#include "sky_core/style.h"

namespace sky {

struct ColourStrength {
  Rgb colour{1.0, 1.0, 1.0};  // largest channel 1 (white for a zero coefficient)
  double strength = 0.0;      // the coefficient's largest channel, 1/km
};

// coefficient = colour * strength, with colour normalised to max(colour) == 1.
ColourStrength colourStrengthFromCoefficient(const Rgb& coefficientPerKm);

// colour / max(colour) * strength; a black colour or a zero strength gives 0.
Rgb coefficientFromColourStrength(const Rgb& colour, double strength);

// The largest channel of a colour or coefficient.
double largestChannel(const Rgb& c);

}  // namespace sky

#include "sky_core/hue.h"

#include <algorithm>

namespace sky {

double largestChannel(const Rgb& c) { return std::max({c[0], c[1], c[2]}); }

ColourStrength colourStrengthFromCoefficient(const Rgb& coefficientPerKm) {
  const double strength = largestChannel(coefficientPerKm);
  if (!(strength > 0.0)) return {{1.0, 1.0, 1.0}, 0.0};
  return {{coefficientPerKm[0] / strength, coefficientPerKm[1] / strength, coefficientPerKm[2] / strength}, strength};
}

Rgb coefficientFromColourStrength(const Rgb& colour, double strength) {
  const double peak = largestChannel(colour);
  if (!(peak > 0.0) || !(strength > 0.0)) return {0.0, 0.0, 0.0};
  const double scale = strength / peak;
  return {std::max(colour[0], 0.0) * scale, std::max(colour[1], 0.0) * scale, std::max(colour[2], 0.0) * scale};
}

}  // namespace sky

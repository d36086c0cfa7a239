// The ground truth: Nishita single scattering in double precision by composite
// Gauss-Legendre quadrature (8 nodes per segment), with the view ray split where the
// integrand has kinks or jumps (planet-shadow boundary, ozone-layer boundaries) so the
// quadrature converges fast. Builds on the shared model's geometry, densities and phase
// functions compiled in double (sky::dbl); only the quadrature is its own.
#pragma once

#include <glm/glm.hpp>

#include "sky_core/model.h"

namespace sky {

struct ReferenceOptions {
  int viewSegments = 64;   // per piece of the view ray (between kinks)
  int lightSegments = 16;  // per piece of each sun ray
};

// Composite 8-point Gauss-Legendre over [a, b] in `segments` equal parts; exact for
// polynomials of degree 15 on each part.
template <class T, class F>
T gaussLegendre(double a, double b, int segments, F&& f) {
  constexpr double kNodes[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  constexpr double kWeights[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  T sum{};
  if (!(b > a) || segments < 1) return sum;
  const double width = (b - a) / segments, half = 0.5 * width;
  for (int s = 0; s < segments; ++s) {
    const double mid = a + (s + 0.5) * width;
    for (int k = 0; k < 4; ++k) {
      sum += f(mid - half * kNodes[k]) * (kWeights[k] * half);
      sum += f(mid + half * kNodes[k]) * (kWeights[k] * half);
    }
  }
  return sum;
}

// Integral of exp(-h/H) along a ray from altitude h (zenith cosine mu) to the top of an
// atmosphere of height Htop over a planet of radius R: the exact "column" O'Neil fits.
double referenceColumn(double R, double Htop, double H, double h, double mu, int segments = 256);

// Sun transmittance from altitude h with sun zenith cosine mu_s (0 in the planet's shadow).
glm::dvec3 referenceSunTransmittance(const dbl::SkyParams& p, double h, double mu_s,
                                     const ReferenceOptions& opts = {});

// In-scattering, transmittance and ground irradiance along one view ray.
dbl::SkySample referenceSky(const dbl::SkyParams& p, double h, double mu, double mu_s, double nu,
                            const ReferenceOptions& opts = {});

// Full radiance (sky, ground, sun disk), composed by the shared model's composeRadiance.
glm::dvec3 referenceRadiance(const dbl::SkyParams& p, const glm::dvec3& d, const glm::dvec3& up,
                             const ReferenceOptions& opts = {});

}  // namespace sky

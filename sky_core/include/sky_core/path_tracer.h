// The multiple-scattering reference: a Monte Carlo path tracer through the same
// atmosphere as the double reference (sky_core/reference.h), in double precision. Free paths
// by delta tracking under a majorant (spectral tracking, Kutz et al. 2017: one path carries
// all three channels, with weights); next-event estimation towards the sun along every segment
// of a path (the camera ray's, and each one after a scattering or a ground bounce): the
// expectation of scattering the sun's light once more anywhere on it, by points drawn where the
// light is (the sun's transmittance by the reference's Gauss-Legendre quadrature, 0 in the
// planet's shadow; the depth to each point by quadrature), so that a path need not survive to
// the sunlit air to see it; scattering by Rayleigh's and Cornette-Shanks' phase functions, a
// Lambertian ground of the style's albedo (or a black one), every order, Russian roulette from
// the fourth.
// The sun disk itself is not part of it (as the reference's sky). With a cloud layer it traces
// the clouds too (PathTracerOptions::clouds): free paths by delta tracking under a majorant that
// adds the cloud's only inside the layer's shell, a cloud's share of each scattering drawn from
// its phase function, the sun's light at a cloud's scattering by next-event estimation (the air's
// transmittance by quadrature, the cloud's by ratio tracking), and the next events along each
// segment dimmed by the cloud's transmittance to them and from them towards the sun.
//
// Directions after a scattering are drawn from a one-sample mixture of the phase functions and
// a guide (PathGuide): a table, per altitude and sun zenith cosine, of where the sky's
// single-scattered light comes from. In twilight the vertices lie in the planet's shadow and
// nearly all of their light arrives from a few degrees about the sunward horizon, which phase
// sampling hits rarely; the mixture's density weights every path, so the estimate stays
// unbiased whatever the guide (it only moves the variance).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "sky_core/model.h"
#include "sky_core/pattern.h"
#include "sky_core/reference.h"

namespace sky {

// Where a vertex's single-scattered light comes from (per unit sun, the three channels each
// normalised to their mean and added), in bins of the local zenith cosine (warped towards the
// horizon) and of the azimuth from the sun's (0 .. pi; the field is mirror-symmetric), for
// bins of altitude and of the sun's zenith cosine there. Built from the reference's sun
// transmittance on a grid and a short march per bin: it only shapes the sampling (of
// directions, and of the next events along each segment).
struct PathGuide {
  static constexpr int kAltitudes = 12, kSuns = 64, kZeniths = 32, kAzimuths = 16;
  static constexpr int kSunAltitudes = 64, kSunCosines = 256;
  double top = 0.0;  // the atmosphere's height (km)
  // The sun's transmittance (the reference's) at kSunAltitudes altitudes (uniform) x
  // kSunCosines zenith cosines (warped as the bins): the approximate light that shapes both the
  // direction bins and where along a segment its next events are drawn.
  std::vector<glm::dvec3> sun;
  // Per (altitude, sun): the cumulative sums over the kZeniths x kAzimuths direction bins
  // (zenith-major), the last one the total (0: no light, phase sampling alone).
  std::vector<float> cdf;
};
PathGuide buildPathGuide(const dbl::SkyParams& p);

struct PathTracerOptions {
  int paths = 1024;         // per direction (the first round, with targetRelativeError)
  std::uint64_t seed = 1;   // the same seed gives the same result, on any number of cores
  // Above 0: more paths until every channel's standard error is at most this fraction of its
  // mean, or maxPaths.
  double targetRelativeError = 0.0;
  int maxPaths = 4000000;
  int maxOrder = 0;         // scattering events counted along a path (the ground's included); 0: all
  bool blackGround = false;  // the ground absorbs everything (else: Lambertian, p.groundAlbedo)
  ReferenceOptions sun;      // the quadrature of each sun ray
  // The share of directions drawn from the guide (0: the phase functions alone), and the guide
  // (null: pathTraceRadiance builds one per call, 0.5 s; callers tracing many directions of one
  // sky build it once).
  double guideFraction = 0.5;
  const PathGuide* guide = nullptr;
  // The cloud layer (projection "layer"; null, or clouds off: the clear sky): a medium beside the
  // air, with the march's own density field (pattern.glsl's cloudLayerDensityAt, in double) read
  // at one detail level everywhere, cloudLod (below 0: the level the march reads along the
  // camera ray, cloudViewDetailLod); extinction cloudOpticalDepth / thickness per unit density,
  // the cloud's tint its single-scattering albedo, cloudPhase its phase function. The layer's
  // frame is the march's: km from the ground point below the viewer, up along +Y (so `up` must
  // be +Y when there are clouds). Light reaches a cloud through the air (the reference's sun
  // transmittance) and through the cloud (ratio tracking); every order, the ground's albedo.
  const dbl::PatternParams* clouds = nullptr;
  double cloudLod = -1.0;
};

struct PathTracedRadiance {
  glm::dvec3 mean{0.0};
  glm::dvec3 standardError{0.0};  // of the mean, per channel
  int paths = 0;
};

// Radiance reaching the viewer (altitude p.viewerAltitude) from direction d (unit, local up
// `up`), per unit of the style's sun illuminance already applied (p.sunIlluminance).
PathTracedRadiance pathTraceRadiance(const dbl::SkyParams& p, const glm::dvec3& d, const glm::dvec3& up,
                                     const PathTracerOptions& options = {});

}  // namespace sky

#include "sky_core/reference.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sky {
namespace {

// Roots of t^2 + 2 b t + c = 0 that lie strictly inside (lo, hi), appended to out.
void appendRootsInside(double a2, double b, double c, double lo, double hi, std::vector<double>& out) {
  // a2 t^2 + 2 b t + c = 0
  if (std::abs(a2) < 1e-14) {
    if (b != 0.0) {
      const double t = -c / (2.0 * b);
      if (t > lo && t < hi) out.push_back(t);
    }
    return;
  }
  const double disc = b * b - a2 * c;
  if (disc < 0.0) return;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  for (double t : {q / a2, (q != 0.0) ? c / q : 0.0})
    if (t > lo && t < hi) out.push_back(t);
}

// Distances along a ray (from altitude h, zenith cosine mu) where it crosses the ozone
// tent's corners, whose densities have kinks there.
void appendOzoneCrossings(const dbl::SkyParams& p, double h, double mu, double lo, double hi,
                          std::vector<double>& out) {
  if (p.ozoneHalfWidth <= 0.0) return;
  const double R = p.planetRadius, r = R + h;
  for (double hk : {p.ozoneCenter - p.ozoneHalfWidth, p.ozoneCenter, p.ozoneCenter + p.ozoneHalfWidth}) {
    if (hk <= 0.0) continue;
    appendRootsInside(1.0, r * mu, (h - hk) * (2.0 * R + h + hk), lo, hi, out);
  }
}

std::vector<double> sortedBreaks(std::vector<double> breaks) {
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  return breaks;
}

// Optical depth along a ray between t0 and t1 (no kink inside).
glm::dvec3 depthBetween(const dbl::SkyParams& p, double h, double mu, double t0, double t1, int segments) {
  return gaussLegendre<glm::dvec3>(t0, t1, segments, [&](double t) {
    return dbl::extinctionAt(p, dbl::altitudeAlongRay(p.planetRadius, h, mu, t));
  });
}

}  // namespace

double referenceColumn(double R, double Htop, double H, double h, double mu, int segments) {
  const double tTop = dbl::distanceToTop(R, Htop, h, mu);
  return gaussLegendre<double>(0.0, tTop, segments, [&](double t) {
    return std::exp(-dbl::altitudeAlongRay(R, h, mu, t) / H);
  });
}

glm::dvec3 referenceSunTransmittance(const dbl::SkyParams& p, double h, double mu_s, const ReferenceOptions& opts) {
  const double R = p.planetRadius;
  if (dbl::rayHitsGround(R, h, mu_s)) return glm::dvec3(0.0);
  const double tTop = dbl::distanceToTop(R, p.atmosphereHeight, h, mu_s);
  std::vector<double> breaks{0.0, tTop};
  appendOzoneCrossings(p, h, mu_s, 0.0, tTop, breaks);
  breaks = sortedBreaks(std::move(breaks));
  glm::dvec3 depth(0.0);
  for (size_t i = 0; i + 1 < breaks.size(); ++i)
    depth += depthBetween(p, h, mu_s, breaks[i], breaks[i + 1], opts.lightSegments);
  return glm::exp(-depth);
}

dbl::SkySample referenceSky(const dbl::SkyParams& p, double h, double mu, double mu_s, double nu,
                            const ReferenceOptions& opts) {
  dbl::SkySample s = dbl::emptySkySample();
  const double R = p.planetRadius, r = R + h;
  const dbl::RaySegment seg = dbl::atmosphereSegment(R, p.atmosphereHeight, h, mu);
  if (!seg.valid) return s;
  s.hitsGround = seg.hitsGround;

  std::vector<double> breaks{seg.tStart, seg.tEnd};
  appendOzoneCrossings(p, h, mu, seg.tStart, seg.tEnd, breaks);
  // The planet's shadow is a cylinder of radius R behind the planet (parallel sunlight):
  // |p - (p.l) l|^2 = R^2 with p.l < 0, p(t) = r up + t d.
  {
    std::vector<double> shadow;
    appendRootsInside(1.0 - nu * nu, r * (mu - mu_s * nu), dbl::radiusSquaredExcess(R, h) - r * r * mu_s * mu_s,
                      seg.tStart, seg.tEnd, shadow);
    for (double t : shadow)
      if (r * mu_s + t * nu < 0.0) breaks.push_back(t);
  }
  breaks = sortedBreaks(std::move(breaks));

  glm::dvec3 depth(0.0), sumR(0.0), sumM(0.0);
  for (size_t piece = 0; piece + 1 < breaks.size(); ++piece) {
    const double a = breaks[piece], b = breaks[piece + 1];
    const int segments = opts.viewSegments;
    const double width = (b - a) / segments;
    for (int k = 0; k < segments; ++k) {
      const double sa = a + k * width, sb = sa + width;
      struct Acc { glm::dvec3 r{0.0}, m{0.0}; Acc& operator+=(const Acc& o) { r += o.r; m += o.m; return *this; }
                   Acc operator*(double w) const { return {r * w, m * w}; } };
      const glm::dvec3 depthAtSa = depth;
      const Acc acc = gaussLegendre<Acc>(sa, sb, 1, [&](double t) {
        const double ht = dbl::altitudeAlongRay(R, h, mu, t);
        const double mu_s_t = dbl::cosineAlongRay(R, h, mu, mu_s, nu, t);
        const glm::dvec3 tr = glm::exp(-(depthAtSa + depthBetween(p, h, mu, sa, t, 1))) *
                              referenceSunTransmittance(p, ht, mu_s_t, opts);
        return Acc{tr * dbl::rayleighDensity(p, ht), tr * dbl::mieDensity(p, ht)};
      });
      sumR += acc.r;
      sumM += acc.m;
      depth += depthBetween(p, h, mu, sa, sb, 1);
    }
  }
  s.inscatter = p.sunIlluminance * (p.rayleighScattering * sumR * dbl::rayleighPhase(nu) +
                                    p.mieScattering * sumM * dbl::cornetteShanksPhase(p.mieG, nu));
  s.transmittance = glm::exp(-depth);
  if (seg.hitsGround) {
    const double mu_s_g = dbl::cosineAlongRay(R, h, mu, mu_s, nu, seg.tEnd);
    s.groundIrradiance = p.sunIlluminance * referenceSunTransmittance(p, 0.0, mu_s_g, opts) * std::max(mu_s_g, 0.0) +
                         p.groundAmbient;
  }
  return s;
}

glm::dvec3 referenceRadiance(const dbl::SkyParams& p, const glm::dvec3& d, const glm::dvec3& up,
                             const ReferenceOptions& opts) {
  const double h = std::max(p.viewerAltitude, 0.0);
  const double mu = std::clamp(glm::dot(d, up), -1.0, 1.0);
  const double mu_s = std::clamp(glm::dot(p.sunDirection, up), -1.0, 1.0);
  const double nu = std::clamp(glm::dot(d, p.sunDirection), -1.0, 1.0);
  const dbl::SkySample s = referenceSky(p, h, mu, mu_s, nu, opts);
  glm::dvec3 horizonInscatter(0.0);
  if (s.hitsGround && p.groundMode == dbl::kGroundHorizon) {
    const glm::dvec3 dh = dbl::horizonDirection(d, up, dbl::horizonCosine(p.planetRadius, h));
    horizonInscatter = referenceSky(p, h, std::clamp(glm::dot(dh, up), -1.0, 1.0), mu_s,
                                    std::clamp(glm::dot(dh, p.sunDirection), -1.0, 1.0), opts).inscatter;
  }
  return dbl::composeRadiance(p, d, s, horizonInscatter);
}

}  // namespace sky

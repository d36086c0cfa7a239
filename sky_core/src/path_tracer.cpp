#include "sky_core/path_tracer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <vector>

namespace sky {
namespace {

constexpr double kPiD = 3.14159265358979323846;

// splitmix64 seeding xoshiro256**: fast, and the same sequence for the same seed everywhere.
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Random {
 public:
  explicit Random(std::uint64_t seed) {
    for (auto& v : s_) v = splitmix(seed);
  }
  double uniform() {  // [0, 1)
    return double(next() >> 11) * 0x1.0p-53;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  std::uint64_t s_[4];
};

std::uint64_t hashDirection(const glm::dvec3& d) {
  std::uint64_t h = 0x84222325cbf29ce4ull;
  for (int c = 0; c < 3; ++c) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &d[c], sizeof bits);
    h = (h ^ bits) * 0x100000001b3ull;
  }
  return h;
}

double average(const glm::dvec3& v) { return (v.x + v.y + v.z) / 3.0; }
double largest(const glm::dvec3& v) { return std::max({v.x, v.y, v.z}); }

// Distances along x + t w (|w| = 1) to a sphere of radius S about the origin: the two roots,
// false when the line misses it.
bool sphereRoots(const glm::dvec3& x, const glm::dvec3& w, double S, double& t0, double& t1) {
  const double b = glm::dot(x, w), c = glm::dot(x, x) - S * S, disc = b * b - c;
  if (disc < 0.0) return false;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  const double a = q, bb = (q != 0.0) ? c / q : q;  // roots q and c / q (stable)
  t0 = std::min(a, bb);
  t1 = std::max(a, bb);
  return true;
}

// A unit vector perpendicular to n, and the third axis: a frame about n.
void frameAbout(const glm::dvec3& n, glm::dvec3& a, glm::dvec3& b) {
  a = glm::normalize(std::abs(n.x) < 0.9 ? glm::cross(n, glm::dvec3(1, 0, 0)) : glm::cross(n, glm::dvec3(0, 1, 0)));
  b = glm::cross(n, a);
}

glm::dvec3 aroundAxis(const glm::dvec3& axis, double cosTheta, double phi) {
  glm::dvec3 a, b;
  frameAbout(axis, a, b);
  const double sinTheta = std::sqrt(std::max(0.0, 1.0 - cosTheta * cosTheta));
  return glm::normalize(axis * cosTheta + (a * std::cos(phi) + b * std::sin(phi)) * sinTheta);
}

// Henyey-Greenstein: its density in the cosine, and a cosine drawn from it.
double henyeyGreenstein(double g, double c) {
  const double d = 1.0 + g * g - 2.0 * g * c;
  return (1.0 - g * g) / (4.0 * kPiD * d * std::sqrt(d));
}
double sampleHenyeyGreenstein(double g, double xi) {
  if (std::abs(g) < 1e-4) return 1.0 - 2.0 * xi;
  const double s = (1.0 - g * g) / (1.0 - g + 2.0 * g * xi);
  return std::clamp((1.0 + g * g - s * s) / (2.0 * g), -1.0, 1.0);
}

struct Medium {
  glm::dvec3 rayleigh, mie, extinction;  // scattering by each, and the extinction (1/km)
  glm::dvec3 cloud{0.0};                 // scattering by the cloud (its share of extinction included)
};

Medium mediumAt(const dbl::SkyParams& p, double h) {
  const double rR = dbl::rayleighDensity(p, h), rM = dbl::mieDensity(p, h), rO = dbl::ozoneDensity(p, h);
  return {p.rayleighScattering * rR, p.mieScattering * rM,
          p.rayleighScattering * rR + p.mieExtinction * rM + p.ozoneAbsorption * rO};
}

// The cloud layer as the path tracer reads it (PathTracerOptions::clouds): the march's density
// field at one detail level, in the shell [R + base, R + base + thickness].
struct CloudField {
  const dbl::PatternParams* q = nullptr;  // null: no clouds
  double R = 0.0, viewer = 0.0, base = 0.0, thick = 1.0, lod = 0.0;
  double sigma = 0.0;     // extinction (1/km) at density 1
  double majorant = 0.0;  // the largest extinction anywhere in the shell
  glm::dvec3 albedo{1.0};
  double inner = 0.0, outer = 0.0;  // the shell's radii

  // Extinction (1/km) at x (planet-centred km; the layer's frame is x - (0, R, 0)).
  double extinction(const glm::dvec3& x) const {
    const double r = glm::length(x);
    const double hf = (r - R - base) / thick;
    if (!(hf > 0.0) || !(hf < 1.0)) return 0.0;
    return sigma * dbl::cloudLayerDensityAt(*q, glm::dvec3(x.x, x.y - R, x.z), hf, viewer, lod);
  }

  bool contains(const glm::dvec3& x) const {
    const double r2 = glm::dot(x, x);
    return r2 >= inner * inner && r2 <= outer * outer;
  }

  // The stretches of x + t w, t in [0, tEnd], inside the shell (at most two): [t[2i], t[2i+1]].
  int stretches(const glm::dvec3& x, const glm::dvec3& w, double tEnd, double (&t)[4]) const {
    double b0 = 0, b1 = 0, a0 = 0, a1 = 0;
    if (!sphereRoots(x, w, outer, b0, b1)) return 0;
    const bool throughInner = sphereRoots(x, w, inner, a0, a1) && a1 > a0;
    double cut[4] = {b0, b1, 0.0, 0.0};
    int n = 2;
    if (throughInner && a0 < b1 && a1 > b0) {
      cut[0] = b0;
      cut[1] = std::max(a0, b0);
      cut[2] = std::min(a1, b1);
      cut[3] = b1;
      n = 4;
    }
    int kept = 0;
    for (int i = 0; i < n; i += 2) {
      const double lo = std::max(cut[i], 0.0), hi = std::min(cut[i + 1], tEnd);
      if (hi > lo) {
        t[kept++] = lo;
        t[kept++] = hi;
      }
    }
    return kept / 2;
  }

  // The cloud's transmittance over [0, tEnd] along x + t w, by ratio tracking under the shell's
  // majorant (unbiased), with Russian roulette once it falls below 0.1.
  template <class Rng>
  double transmittance(const glm::dvec3& x, const glm::dvec3& w, double tEnd, Rng& rng) const {
    double t[4];
    const int n = stretches(x, w, tEnd, t);
    double T = 1.0;
    for (int i = 0; i < n; ++i) {
      for (double s = t[2 * i];;) {
        s -= std::log(1.0 - rng.uniform()) / majorant;
        if (s >= t[2 * i + 1]) break;
        T *= std::max(1.0 - extinction(x + w * s) / majorant, 0.0);
        if (T < 0.1) {
          if (rng.uniform() >= T / 0.1) return 0.0;
          T = 0.1;
        }
      }
    }
    return T;
  }
};

// The largest density the layer can have: the noise's is at most 1, a shape's its strength.
double largestCloudDensity(const dbl::PatternParams& q) {
  double most = 1.0;
  for (int i = 0; i < q.cloudBlobCount; ++i) most = std::max(most, double(q.cloudBlobStrengths[i / 4][i % 4]));
  for (int i = 0; i < q.cloudSplineCount; ++i) most = std::max(most, double(q.cloudSplineSpans[i].w));
  return most;
}

CloudField cloudFieldFor(const dbl::SkyParams& p, const PathTracerOptions& o, const glm::dvec3& d, const glm::dvec3& up) {
  CloudField f;
  if (!o.clouds || o.clouds->cloudsEnabled == 0 || o.clouds->cloudProjection != dbl::kCloudProjectionLayer) return f;
  const dbl::PatternParams& q = *o.clouds;
  f.q = &q;
  f.R = p.planetRadius;
  f.viewer = std::max(p.viewerAltitude, 0.0);
  f.base = q.cloudBaseKm;
  f.thick = std::max(q.cloudThicknessKm, 1e-3);  // as the march
  f.lod = o.cloudLod >= 0.0 ? o.cloudLod : dbl::cloudViewDetailLod(p, q, d, up);
  f.sigma = q.cloudOpticalDepth / f.thick;
  f.majorant = std::max(f.sigma * largestCloudDensity(q), 1e-12);
  f.albedo = glm::clamp(glm::dvec3(q.cloudTint), 0.0, 1.0);
  f.inner = f.R + f.base;
  f.outer = f.R + f.base + f.thick;
  return f;
}

// Runs task(i) for i in 0 .. count - 1 on every core (each i once, in no particular order).
template <class Task>
void onEveryCore(std::int64_t count, Task&& task) {
  std::atomic<std::int64_t> next{0};
  auto work = [&] {
    for (std::int64_t i; (i = next.fetch_add(1)) < count;) task(i);
  };
  const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
  std::vector<std::thread> pool;
  for (int k = 1; k < threads && k < count; ++k) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

// ---------------------------------------------------------------------------------------------
// The guide (path_tracer.h).

// The guide's warp of a cosine: bins uniform in sign(c) sqrt(|c|), fine about 0 (the horizon).
double warpCosine(double c) { return std::copysign(std::sqrt(std::abs(c)), c); }
double unwarpCosine(double x) { return x * std::abs(x); }
int cosineBin(double c, int n) { return std::clamp(int((warpCosine(std::clamp(c, -1.0, 1.0)) + 1.0) * 0.5 * n), 0, n - 1); }
double cosineEdge(int k, int n) { return unwarpCosine(-1.0 + 2.0 * double(k) / double(n)); }
double cosineCentre(int k, int n) { return unwarpCosine(-1.0 + (2.0 * double(k) + 1.0) / double(n)); }
int altitudeBin(double h, double top) {
  return std::clamp(int(std::sqrt(std::clamp(h / top, 0.0, 1.0)) * PathGuide::kAltitudes), 0, PathGuide::kAltitudes - 1);
}
constexpr int kGuideDirections = PathGuide::kZeniths * PathGuide::kAzimuths;

// A vertex's frame for the guide: up, the sun's azimuth, the third axis; and its table slice.
struct GuideFrame {
  glm::dvec3 up, sunward, across;
  const float* cdf = nullptr;  // kGuideDirections cumulative sums, or null (no light)
};

GuideFrame guideFrame(const PathGuide& g, const glm::dvec3& x, const glm::dvec3& sun, double R) {
  GuideFrame f;
  const double r = glm::length(x);
  f.up = x / r;
  const double mu_s = std::clamp(glm::dot(f.up, sun), -1.0, 1.0);
  const glm::dvec3 flat = sun - mu_s * f.up;
  if (glm::dot(flat, flat) > 1e-20) {
    f.sunward = glm::normalize(flat);
    f.across = glm::cross(f.up, f.sunward);
  } else {
    frameAbout(f.up, f.sunward, f.across);
  }
  const size_t slice = size_t(altitudeBin(r - R, g.top) * PathGuide::kSuns + cosineBin(mu_s, PathGuide::kSuns));
  const float* cdf = g.cdf.data() + slice * size_t(kGuideDirections);
  if (cdf[kGuideDirections - 1] > 0.0f) f.cdf = cdf;
  return f;
}

// The guide's density (per steradian) of direction w at a vertex whose slice has light.
double guideDensity(const GuideFrame& f, const glm::dvec3& w) {
  const double mu = std::clamp(glm::dot(w, f.up), -1.0, 1.0);
  const double phi = std::atan2(std::abs(glm::dot(w, f.across)), glm::dot(w, f.sunward));  // 0 .. pi
  const int i = cosineBin(mu, PathGuide::kZeniths);
  const int j = std::clamp(int(phi / kPiD * PathGuide::kAzimuths), 0, PathGuide::kAzimuths - 1);
  const int k = i * PathGuide::kAzimuths + j;
  const double mass = double(f.cdf[k]) - (k > 0 ? double(f.cdf[k - 1]) : 0.0);
  const double dMu = cosineEdge(i + 1, PathGuide::kZeniths) - cosineEdge(i, PathGuide::kZeniths);
  const double dPhi = kPiD / PathGuide::kAzimuths;
  return mass / double(f.cdf[kGuideDirections - 1]) / (2.0 * dMu * dPhi);
}

glm::dvec3 sampleGuide(const GuideFrame& f, double u0, double u1, double u2, double u3) {
  const float* end = f.cdf + kGuideDirections;
  const int k = int(std::min<std::ptrdiff_t>(std::upper_bound(f.cdf, end, float(u0 * f.cdf[kGuideDirections - 1])) - f.cdf,
                                             kGuideDirections - 1));
  const int i = k / PathGuide::kAzimuths, j = k % PathGuide::kAzimuths;
  const double m0 = cosineEdge(i, PathGuide::kZeniths), m1 = cosineEdge(i + 1, PathGuide::kZeniths);
  const double mu = std::clamp(m0 + (m1 - m0) * u1, -1.0, 1.0);
  const double phi = (double(j) + u2) * kPiD / PathGuide::kAzimuths * (u3 < 0.5 ? 1.0 : -1.0);
  const double sinV = std::sqrt(std::max(0.0, 1.0 - mu * mu));
  return glm::normalize(f.up * mu + (f.sunward * std::cos(phi) + f.across * std::sin(phi)) * sinV);
}

// The guide's sun transmittance, bilinear on its grid.
glm::dvec3 guideSun(const PathGuide& g, double h, double mu_s) {
  constexpr int kH = PathGuide::kSunAltitudes, kS = PathGuide::kSunCosines;
  const double fy = std::clamp(h / g.top, 0.0, 1.0) * (kH - 1);
  const double fx = (warpCosine(std::clamp(mu_s, -1.0, 1.0)) + 1.0) * 0.5 * (kS - 1);
  const int y0 = std::min(int(fy), kH - 2), x0 = std::min(int(fx), kS - 2);
  const double ay = fy - y0, ax = fx - x0;
  auto at = [&](int y, int x) { return g.sun[size_t(y * kS + x)]; };
  return glm::mix(glm::mix(at(y0, x0), at(y0, x0 + 1), ax), glm::mix(at(y0 + 1, x0), at(y0 + 1, x0 + 1), ax), ay);
}

}  // namespace

PathGuide buildPathGuide(const dbl::SkyParams& p) {
  PathGuide g;
  const double R = p.planetRadius, top = std::max(p.atmosphereHeight, 1e-6);
  g.top = top;
  constexpr int kH = PathGuide::kSunAltitudes, kS = PathGuide::kSunCosines;
  g.sun.resize(size_t(kH * kS));
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kS; ++x)
      g.sun[size_t(y * kS + x)] = referenceSunTransmittance(p, top * y / (kH - 1), unwarpCosine(-1.0 + 2.0 * x / (kS - 1)));
  const size_t slices = size_t(PathGuide::kAltitudes * PathGuide::kSuns);
  g.cdf.assign(slices * size_t(kGuideDirections), 0.0f);
  onEveryCore(std::int64_t(slices), [&](std::int64_t slice) {
    const size_t index = size_t(slice);
    const int ih = int(index) / PathGuide::kSuns, is = int(index) % PathGuide::kSuns;
    const double u = (ih + 0.5) / PathGuide::kAltitudes, h = top * u * u;
    const double mu_s = cosineCentre(is, PathGuide::kSuns);
    const glm::dvec3 x(0.0, R + h, 0.0), sun(std::sqrt(std::max(0.0, 1.0 - mu_s * mu_s)), mu_s, 0.0);
    std::vector<glm::dvec3> light(static_cast<size_t>(kGuideDirections));
    std::vector<double> solid(static_cast<size_t>(kGuideDirections));
    glm::dvec3 mean(0.0);
    double total = 0.0;
    for (int i = 0; i < PathGuide::kZeniths; ++i) {
      const double mu = cosineCentre(i, PathGuide::kZeniths);
      const double dMu = cosineEdge(i + 1, PathGuide::kZeniths) - cosineEdge(i, PathGuide::kZeniths);
      const double sinV = std::sqrt(std::max(0.0, 1.0 - mu * mu));
      for (int j = 0; j < PathGuide::kAzimuths; ++j) {
        const double phi = (j + 0.5) * kPiD / PathGuide::kAzimuths;
        const glm::dvec3 w(sinV * std::cos(phi), mu, sinV * std::sin(phi));
        double t0 = 0, tTop = 0, g0 = 0, g1 = 0;
        sphereRoots(x, w, R + top, t0, tTop);
        const bool ground = sphereRoots(x, w, R, g0, g1) && g1 > 0.0 && g0 > 0.0;
        const double span = ground ? g0 : std::max(tTop, 0.0);
        const double nu = glm::dot(w, sun);
        const double phaseR = dbl::rayleighPhase(nu), phaseM = dbl::cornetteShanksPhase(p.mieG, nu);
        glm::dvec3 L(0.0), depth(0.0);
        constexpr int kSteps = 24;
        for (int k = 0; k < kSteps; ++k) {
          const double a = double(k) / kSteps, b = double(k + 1) / kSteps, c = (k + 0.5) / kSteps;
          const double t = span * c * c, dt = span * (b * b - a * a);
          const glm::dvec3 y = x + w * t;
          const double r = glm::length(y);
          const Medium m = mediumAt(p, std::max(r - R, 0.0));
          const glm::dvec3 T = glm::exp(-(depth + m.extinction * (0.5 * dt)));
          L += T * (m.rayleigh * phaseR + m.mie * phaseM) * guideSun(g, r - R, glm::dot(y / r, sun)) * dt;
          depth += m.extinction * dt;
        }
        if (ground) {
          const glm::dvec3 n = glm::normalize(x + w * span);
          const double cosSun = glm::dot(n, sun);
          if (cosSun > 0.0) L += glm::exp(-depth) * p.groundAlbedo / kPiD * cosSun * guideSun(g, 0.0, cosSun);
        }
        const int bin = i * PathGuide::kAzimuths + j;
        light[size_t(bin)] = L;
        solid[size_t(bin)] = dMu * (kPiD / PathGuide::kAzimuths);
        mean += L * solid[size_t(bin)];
        total += solid[size_t(bin)];
      }
    }
    mean /= total;
    float* cdf = g.cdf.data() + index * size_t(kGuideDirections);
    double sum = 0.0;
    for (int b = 0; b < kGuideDirections; ++b) {
      double v = 0.0;
      for (int c = 0; c < 3; ++c)
        if (mean[c] > 0.0 && std::isfinite(light[size_t(b)][c])) v += light[size_t(b)][c] / mean[c];
      sum += v * solid[size_t(b)];
      cdf[b] = float(sum);
    }
    if (!(sum > 0.0) || !std::isfinite(sum)) std::fill(cdf, cdf + kGuideDirections, 0.0f);
  });
  return g;
}

namespace {

struct Tracer {
  const dbl::SkyParams& p;
  const PathTracerOptions& o;
  double R, top, majorant;
  const PathGuide* guide;
  CloudField clouds;

  // The cloud's transmittance along x + t w over [0, t] (1 without clouds).
  double cloudTransmittance(const glm::dvec3& x, const glm::dvec3& w, double t, Random& rng) const {
    return clouds.q ? clouds.transmittance(x, w, t, rng) : 1.0;
  }
  // ... and from x towards the sun, out of the shell.
  double cloudShadow(const glm::dvec3& x, Random& rng) const {
    return clouds.q ? clouds.transmittance(x, p.sunDirection, 2.0 * top, rng) : 1.0;
  }

  // The sun's light at x (altitude h), through the atmosphere, 0 in the planet's shadow.
  glm::dvec3 sunAt(const glm::dvec3& x) const {
    const double r = glm::length(x);
    const double h = std::max(r - R, 0.0);
    const double mu_s = std::clamp(glm::dot(x / r, p.sunDirection), -1.0, 1.0);
    return p.sunIlluminance * referenceSunTransmittance(p, h, mu_s, o.sun);
  }

  // The extinction's integral over [a, b] along x + t w, by 3-point Gauss-Legendre.
  glm::dvec3 depthOver(const glm::dvec3& x, const glm::dvec3& w, double a, double b) const {
    static constexpr double kNode = 0.7745966692414834, kWeightEnd = 5.0 / 18.0, kWeightMid = 8.0 / 18.0;
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    auto ext = [&](double t) { return mediumAt(p, std::max(glm::length(x + w * t) - R, 0.0)).extinction; };
    return (b - a) * (kWeightEnd * (ext(mid - half * kNode) + ext(mid + half * kNode)) + kWeightMid * ext(mid));
  }

  // The next events along one segment, x + t w for t in [0, tEnd] (and on the ground at its end,
  // if it ends there): the expectation of the sun's light scattered once more towards x, per unit
  // path weight. The segment is marched in kSteps steps (squares of uniform steps: fine near x)
  // with the optical depth by Gauss-Legendre; kEvents points are drawn in it, stratified, from
  // a mixture of the steps' approximate light (the guide's sun) and, defensively, of sigma_s T
  // alone; at each the sun's transmittance is the reference's and the depth to it exact to the
  // quadrature. Replaces next events at tentative collisions: a path no longer has to survive
  // to the sunlit air to see it (in twilight the light comes through optical depths of 5 and
  // more).
  glm::dvec3 segmentLight(const glm::dvec3& x, const glm::dvec3& w, double tEnd, bool toGround, Random& rng) const {
    constexpr int kSteps = 32, kEvents = 4;
    glm::dvec3 out(0.0);
    if (!(tEnd > 0.0)) return out;
    const double nu = std::clamp(glm::dot(w, p.sunDirection), -1.0, 1.0);
    const double phaseR = dbl::rayleighPhase(nu), phaseM = dbl::cornetteShanksPhase(p.mieG, nu);
    double edge[kSteps + 1];
    glm::dvec3 depth[kSteps + 1];
    glm::dvec3 lit[kSteps], seen[kSteps];
    glm::dvec3 litSum(0.0), seenSum(0.0);
    depth[0] = glm::dvec3(0.0);
    for (int k = 0; k <= kSteps; ++k) {
      const double u = double(k) / kSteps;
      edge[k] = tEnd * u * u;
    }
    for (int k = 0; k < kSteps; ++k) {
      depth[k + 1] = depth[k] + depthOver(x, w, edge[k], edge[k + 1]);
      const double tm = 0.5 * (edge[k] + edge[k + 1]), dt = edge[k + 1] - edge[k];
      const glm::dvec3 y = x + w * tm;
      const double r = glm::length(y);
      const Medium m = mediumAt(p, std::max(r - R, 0.0));
      const glm::dvec3 T = glm::exp(-0.5 * (depth[k] + depth[k + 1]));
      seen[k] = T * (m.rayleigh + m.mie) * dt;
      lit[k] = T * (m.rayleigh * phaseR + m.mie * phaseM) * guideSun(*guide, r - R, glm::dot(y / r, p.sunDirection)) * dt;
      litSum += lit[k];
      seenSum += seen[k];
    }
    // Each channel's shape normalised and the three added (each gets a third of its own best).
    auto shape = [](const glm::dvec3& v, const glm::dvec3& sum) {
      double s = 0.0;
      for (int c = 0; c < 3; ++c)
        if (sum[c] > 0.0) s += v[c] / sum[c];
      return s / 3.0;
    };
    double pdf[kSteps];
    double litTotal = 0.0, seenTotal = 0.0;
    for (int k = 0; k < kSteps; ++k) {
      litTotal += shape(lit[k], litSum);
      seenTotal += shape(seen[k], seenSum);
    }
    const double litShare = litTotal > 0.0 ? 0.75 : 0.0;
    double total = 0.0;
    for (int k = 0; k < kSteps; ++k) {
      pdf[k] = (litShare > 0.0 ? litShare * shape(lit[k], litSum) / litTotal : 0.0) +
               (seenTotal > 0.0 ? (1.0 - litShare) * shape(seen[k], seenSum) / seenTotal : 0.0);
      total += pdf[k];
    }
    if (total > 0.0) {
      for (int e = 0; e < kEvents; ++e) {
        double xi = (double(e) + rng.uniform()) / kEvents * total;
        int k = 0;
        while (k < kSteps - 1 && xi >= pdf[k]) xi -= pdf[k++];
        if (!(pdf[k] > 0.0)) continue;
        const double dt = edge[k + 1] - edge[k];
        const double t = edge[k] + dt * std::clamp(xi / pdf[k], 0.0, 1.0);
        const glm::dvec3 y = x + w * t;
        const Medium m = mediumAt(p, std::max(glm::length(y) - R, 0.0));
        const glm::dvec3 sun = sunAt(y);
        if (!(sun.x > 0.0 || sun.y > 0.0 || sun.z > 0.0)) continue;
        const double clouded = clouds.q ? cloudTransmittance(x, w, t, rng) * cloudShadow(y, rng) : 1.0;
        if (!(clouded > 0.0)) continue;
        const glm::dvec3 T = glm::exp(-(depth[k] + depthOver(x, w, edge[k], t))) * clouded;
        out += T * (m.rayleigh * phaseR + m.mie * phaseM) * sun * (dt * total / pdf[k] / kEvents);
      }
    }
    if (toGround && !o.blackGround) {
      const glm::dvec3 g = x + w * tEnd;
      const glm::dvec3 n = glm::normalize(g);
      const double cosSun = glm::dot(n, p.sunDirection);
      if (cosSun > 0.0) {
        const double clouded = clouds.q ? cloudTransmittance(x, w, tEnd, rng) * cloudShadow(n * R, rng) : 1.0;
        out += glm::exp(-depth[kSteps]) * clouded * p.groundAlbedo / kPiD * cosSun * sunAt(n * R);
      }
    }
    return out;
  }

  glm::dvec3 trace(glm::dvec3 x, glm::dvec3 w, Random& rng) const {
    glm::dvec3 L(0.0), beta(1.0);
    int order = 0;
    for (int bounce = 0; bounce < 100000; ++bounce) {
      // Into the atmosphere if outside it; the boundaries along w.
      double t0 = 0, t1 = 0;
      if (glm::dot(x, x) > top * top) {
        if (!sphereRoots(x, w, top, t0, t1) || t1 <= 0.0) return L;
        x += w * std::max(t0, 0.0);
      }
      double tTop = 0;
      if (!sphereRoots(x, w, top, t0, tTop)) return L;
      double tGround = -1.0, g0 = 0, g1 = 0;
      if (sphereRoots(x, w, R, g0, g1) && g1 > 0.0) tGround = std::max(g0, 0.0);
      const bool toGround = tGround >= 0.0 && tGround < tTop;
      const double tEnd = toGround ? tGround : std::max(tTop, 0.0);
      // The next scattering's light from the sun along this segment, in expectation.
      // (A segment that starts inside the cloud layer takes its next events at its collisions
      // instead, the air's share with the cloud's: its light is mostly the cloud's, which the
      // expectation along the segment would track through the cloud at every one of its events.
      // The choice depends only on where the segment starts, so both estimates stay unbiased.)
      const bool fromCloud = clouds.q && clouds.contains(x);
      const bool nextEvents = o.maxOrder <= 0 || order < o.maxOrder;
      if (nextEvents && !fromCloud) L += beta * segmentLight(x, w, tEnd, toGround, rng);
      // Delta tracking with spectral weights (Kutz et al. 2017, the average-based probabilities),
      // in pieces: the air's majorant, plus the cloud's inside the shell.
      double pieceEnd[5] = {tEnd};
      bool pieceCloud[5] = {false};
      int pieces = 1;
      if (clouds.q) {
        double c[4];
        const int n = clouds.stretches(x, w, tEnd, c);
        pieces = 0;
        double at = 0.0;
        for (int i = 0; i < n; ++i) {
          if (c[2 * i] > at) {
            pieceEnd[pieces] = c[2 * i];
            pieceCloud[pieces++] = false;
          }
          pieceEnd[pieces] = c[2 * i + 1];
          pieceCloud[pieces++] = true;
          at = c[2 * i + 1];
        }
        if (at < tEnd || pieces == 0) {
          pieceEnd[pieces] = tEnd;
          pieceCloud[pieces++] = false;
        }
      }
      double t = 0.0;
      bool scattered = false;
      Medium m{};
      for (int piece = 0; piece < pieces;) {
        const double bound = pieceCloud[piece] ? majorant + clouds.majorant : majorant;
        t -= std::log(1.0 - rng.uniform()) / bound;
        if (t >= pieceEnd[piece]) {
          t = pieceEnd[piece++];  // the flight starts anew at the piece's end (memoryless)
          continue;
        }
        const glm::dvec3 y = x + w * t;
        m = mediumAt(p, std::max(glm::length(y) - R, 0.0));
        if (pieceCloud[piece]) {
          const double c = clouds.extinction(y);
          m.cloud = clouds.albedo * c;
          m.extinction += glm::dvec3(c);
        }
        const glm::dvec3 scatter = m.rayleigh + m.mie + m.cloud, absorb = glm::max(m.extinction - scatter, 0.0),
                         null = glm::max(glm::dvec3(bound) - m.extinction, 0.0);
        const double cs = average(scatter * beta), ca = average(absorb * beta), cn = average(null * beta),
                     sum = cs + ca + cn;
        if (!(sum > 0.0)) return L;
        const double xi = rng.uniform() * sum;
        if (xi < ca) return L;  // absorbed
        if (xi < ca + cs) {
          beta /= bound * (cs / sum);  // times sigma_s, applied with the phase below
          x = y;
          scattered = true;
          break;
        }
        beta *= null / (bound * (cn / sum));
      }
      if (!scattered) {
        if (!toGround || o.blackGround) return L;  // out to space, or into a black ground
        x += w * tGround;
        const glm::dvec3 n = glm::normalize(x);
        x = n * R;  // on the ground exactly
        if (fromCloud && nextEvents) {
          const double cosSun = glm::dot(n, p.sunDirection);
          if (cosSun > 0.0) L += beta * p.groundAlbedo / kPiD * cosSun * sunAt(x) * cloudShadow(x, rng);
        }
        ++order;
        // (its next event was taken with the segment's)
        if (o.maxOrder > 0 && order >= o.maxOrder) return L;
        // A Lambertian bounce: cosine-weighted, the albedo its weight.
        const double u = rng.uniform(), phi = 2.0 * kPiD * rng.uniform();
        w = aroundAxis(n, std::sqrt(u), phi);
        beta *= p.groundAlbedo;
        x += n * 1e-9;
      } else {
        // The sun's light scattered here by the cloud (the air's was taken with the segment's).
        // (and the air's too, on a segment from inside the cloud layer).
        const double cloudShare = average(m.cloud) / std::max(average(m.rayleigh + m.mie + m.cloud), 1e-300);
        if ((cloudShare > 0.0 || fromCloud) && nextEvents) {
          const glm::dvec3 sun = sunAt(x);
          if (sun.x > 0.0 || sun.y > 0.0 || sun.z > 0.0) {
            const double nu = std::clamp(glm::dot(w, p.sunDirection), -1.0, 1.0);
            glm::dvec3 phase = m.cloud * dbl::cloudPhase(nu);
            if (fromCloud) phase += m.rayleigh * dbl::rayleighPhase(nu) + m.mie * dbl::cornetteShanksPhase(p.mieG, nu);
            L += beta * phase * sun * cloudShadow(x, rng);
          }
        }
        ++order;  // (its next event was taken with the segment's)
        if (o.maxOrder > 0 && order >= o.maxOrder) return L;
        // The next direction from a mixture: with probability guideFraction the guide (of the
        // air's share), else the cloud's phase function (its share), uniform (Rayleigh-like) or
        // Henyey-Greenstein at g (Mie-like); weighted by the phase functions over the whole
        // mixture's density (one-sample multiple importance sampling).
        const double q = average(m.rayleigh) / std::max(average(m.rayleigh + m.mie), 1e-300);
        GuideFrame frame;
        if (o.guideFraction > 0.0 && cloudShare < 1.0) frame = guideFrame(*guide, x, p.sunDirection, R);
        const double a = frame.cdf ? std::clamp(o.guideFraction, 0.0, 1.0) * (1.0 - cloudShare) : 0.0;
        glm::dvec3 next;
        if (a > 0.0 && rng.uniform() < a) {
          next = sampleGuide(frame, rng.uniform(), rng.uniform(), rng.uniform(), rng.uniform());
        } else if (cloudShare > 0.0 && rng.uniform() * (1.0 - a) < cloudShare) {
          const double g = rng.uniform() < double(dbl::kCloudBackwardWeight) ? double(dbl::kCloudBackwardG)
                                                                              : double(dbl::kCloudForwardG);
          next = aroundAxis(w, sampleHenyeyGreenstein(g, rng.uniform()), 2.0 * kPiD * rng.uniform());
        } else {
          const double cosTheta =
              rng.uniform() < q ? 1.0 - 2.0 * rng.uniform() : sampleHenyeyGreenstein(p.mieG, rng.uniform());
          next = aroundAxis(w, cosTheta, 2.0 * kPiD * rng.uniform());
        }
        const double c = std::clamp(glm::dot(w, next), -1.0, 1.0);
        double pdfPhase = q / (4.0 * kPiD) + (1.0 - q) * henyeyGreenstein(p.mieG, c);
        glm::dvec3 phase = m.rayleigh * dbl::rayleighPhase(c) + m.mie * dbl::cornetteShanksPhase(p.mieG, c);
        double pdf = 0.0;
        if (cloudShare > 0.0) {
          // The mixture without the guide: cloudShare of the cloud's lobes, the rest the air's.
          const double cloudPdf = (1.0 - double(dbl::kCloudBackwardWeight)) * henyeyGreenstein(dbl::kCloudForwardG, c) +
                                  double(dbl::kCloudBackwardWeight) * henyeyGreenstein(dbl::kCloudBackwardG, c);
          const double rest = 1.0 - a;  // the share not drawn from the guide
          pdf = cloudShare * cloudPdf + (rest - cloudShare) * pdfPhase + (a > 0.0 ? a * guideDensity(frame, next) : 0.0);
          phase += m.cloud * dbl::cloudPhase(c);
        } else {
          pdf = (1.0 - a) * pdfPhase + (a > 0.0 ? a * guideDensity(frame, next) : 0.0);
        }
        beta *= phase / pdf;
        w = next;
      }
      // Russian roulette from the fourth event on.
      if (order >= 3) {
        const double survive = std::clamp(largest(beta), 0.05, 1.0);
        if (rng.uniform() >= survive) return L;
        beta /= survive;
      }
    }
    return L;
  }
};

}  // namespace

PathTracedRadiance pathTraceRadiance(const dbl::SkyParams& p, const glm::dvec3& d, const glm::dvec3& up,
                                     const PathTracerOptions& options) {
  PathTracedRadiance out;
  const double R = p.planetRadius, top = R + p.atmosphereHeight;
  // The largest extinction anywhere: every density is at most 1 (exponentials above the
  // ground, the ozone tent at its peak).
  const double majorant = std::max(largest(p.rayleighScattering + p.mieExtinction + p.ozoneAbsorption), 1e-12);
  // The guide: the caller's, or one for this call.
  PathGuide own;
  const PathGuide* guide = options.guide;
  if (!guide) {
    own = buildPathGuide(p);
    guide = &own;
  }
  const Tracer tracer{p, options, R, top, majorant, guide, cloudFieldFor(p, options, d, up)};
  const glm::dvec3 start = glm::normalize(up) * (R + std::max(p.viewerAltitude, 0.0));
  const glm::dvec3 w = glm::normalize(d);
  const std::uint64_t base = options.seed ^ hashDirection(d);
  // Paths in batches of kBatch, batch b with its own generator: the same result for a seed on
  // any number of cores; batches run on every core, their sums added in batch order.
  constexpr int kBatch = 256;
  struct Sums {
    glm::dvec3 sum{0.0}, sumSq{0.0};
  };
  auto runBatch = [&](std::int64_t b, int count) {
    std::uint64_t key = base + std::uint64_t(b) * 0x9e3779b97f4a7c15ull;
    Random rng(splitmix(key));
    Sums s;
    for (int i = 0; i < count; ++i) {
      glm::dvec3 L = tracer.trace(start, w, rng);
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(L[c])) L[c] = 0.0;
      s.sum += L;
      s.sumSq += L * L;
    }
    return s;
  };
  const std::int64_t first = std::max(options.paths, 1);
  const std::int64_t cap = std::max<std::int64_t>(first, options.maxPaths);
  glm::dvec3 sum(0.0), sumSq(0.0);
  std::int64_t n = 0;
  std::int64_t want = first;
  while (true) {
    // Trace paths n .. want - 1 (whole batches, the last one partial).
    const std::int64_t b0 = n / kBatch, b1 = (want + kBatch - 1) / kBatch;
    std::vector<Sums> batches(size_t(b1 - b0));
    onEveryCore(b1 - b0, [&](std::int64_t i) {
      const std::int64_t b = b0 + i;
      batches[size_t(i)] = runBatch(b, int(std::min<std::int64_t>(kBatch, want - b * kBatch)));
    });
    for (const Sums& s : batches) {
      sum += s.sum;
      sumSq += s.sumSq;
    }
    n = want;
    const glm::dvec3 mean = sum / double(n);
    const glm::dvec3 variance = glm::max(sumSq / double(n) - mean * mean, 0.0) * (double(n) / double(std::max<std::int64_t>(n - 1, 1)));
    out.mean = mean;
    out.standardError = glm::sqrt(variance / double(n));
    if (!(options.targetRelativeError > 0.0) || n >= cap) break;
    double worst = 0.0;
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, mean[c] > 0.0 ? out.standardError[c] / mean[c] : 0.0);
    if (worst <= options.targetRelativeError) break;
    // The standard error falls as 1 / sqrt(n): aim a little past the paths it asks for, whole batches.
    const double factor = std::clamp(1.1 * (worst / options.targetRelativeError) * (worst / options.targetRelativeError), 1.25, 16.0);
    want = std::min(cap, ((std::int64_t(double(n) * factor) + kBatch - 1) / kBatch) * kBatch);
  }
  out.paths = int(std::min<std::int64_t>(n, std::numeric_limits<int>::max()));
  return out;
}

}  // namespace sky

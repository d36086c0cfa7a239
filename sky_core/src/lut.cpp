#include "sky_core/lut.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>

#include "on_every_core.h"

namespace sky {
namespace {
glm::vec3 finiteOrZero(glm::vec3 v) {
  for (int c = 0; c < 3; ++c)
    if (!std::isfinite(v[c])) v[c] = 0.0f;
  return v;
}

using detail::onEveryCore;
}  // namespace

bool sameTransmittanceInputs(const gpu::SkyParams& a, const gpu::SkyParams& b) {
  return a.transmittanceWidth == b.transmittanceWidth && a.transmittanceHeight == b.transmittanceHeight &&
         a.planetRadius == b.planetRadius && a.atmosphereHeight == b.atmosphereHeight &&
         a.rayleighScaleHeight == b.rayleighScaleHeight && a.mieScaleHeight == b.mieScaleHeight &&
         a.ozoneCenter == b.ozoneCenter && a.ozoneHalfWidth == b.ozoneHalfWidth &&
         a.rayleighScattering == b.rayleighScattering && a.mieExtinction == b.mieExtinction &&
         a.ozoneAbsorption == b.ozoneAbsorption;
}

bool sameMultipleScatteringInputs(const gpu::SkyParams& a, const gpu::SkyParams& b) {
  return sameTransmittanceInputs(a, b) && a.mieScattering == b.mieScattering && a.groundAlbedo == b.groundAlbedo;
}

bool sameViewTableInputs(const gpu::SkyParams& a, const gpu::SkyParams& b) {
  return sameTransmittanceInputs(a, b) && a.model == b.model && a.viewSamples == b.viewSamples &&
         a.viewerAltitude == b.viewerAltitude && a.mieScattering == b.mieScattering &&
         a.sunIlluminance == b.sunIlluminance && a.sunDirection.y == b.sunDirection.y &&
         a.multipleScattering == b.multipleScattering &&
         (a.multipleScattering == 0.0f || sameMultipleScatteringInputs(a, b));
}

TransmittanceTable bakeTransmittanceTable(const gpu::SkyParams& p) {
  TransmittanceTable t;
  t.width = p.transmittanceWidth;
  t.height = p.transmittanceHeight;
  t.texels.resize(size_t(t.width) * size_t(t.height));
  // Rows on every core (an atmosphere edit of a multiple-scattering style waits for it).
  auto rows = [&](int first, int step) {
    for (int y = first; y < t.height; y += step)
      for (int x = 0; x < t.width; ++x)
        t.texels[size_t(y) * size_t(t.width) + size_t(x)] = finiteOrZero(gpu::transmittanceTableTexel(p, x, y));
  };
  onEveryCore(rows);
  return t;
}

ViewTable bakeViewTable(gpu::SkyParams& p, const TransmittanceTable& transmittance,
                        const MultipleScatteringTable* multiple, int width, int height) {
  ViewTable v;
  v.width = std::max(width, 2);
  v.height = std::max(height + (height & 1), 2);
  p.viewTableWidth = v.width;
  p.viewTableHeight = v.height;
  p.viewTableMuS = std::clamp(p.sunDirection.y, -1.0f, 1.0f);
  const size_t count = size_t(v.width) * size_t(v.height);
  for (auto& plane : v.planes) plane.resize(count);
  const gpu::SkyParams bake = p;
  auto rows = [&](int first, int step) {
    const TransmittanceTableScope scope(&transmittance, nullptr, multiple);
    for (int y = first; y < v.height; y += step)
      for (int x = 0; x < v.width; ++x) {
        const gpu::LutView t = gpu::viewTableBakeTexel(bake, x, y);
        const size_t i = size_t(y) * size_t(v.width) + size_t(x);
        v.planes[0][i] = finiteOrZero(t.rayleigh);
        v.planes[1][i] = finiteOrZero(t.mie);
        v.planes[2][i] = finiteOrZero(t.transmittance);
        v.planes[3][i] = finiteOrZero(t.multiple);
      }
  };
  onEveryCore(rows);
  return v;
}

TransmittanceTableScope::TransmittanceTableScope(const TransmittanceTable* table, const ViewTable* view,
                                                 const MultipleScatteringTable* multiple)
    : previous_(detail::currentTransmittance), previousView_(detail::currentView),
      previousMultiple_(detail::currentMultiple) {
  detail::currentTransmittance = table;
  detail::currentView = view;
  detail::currentMultiple = multiple;
}
TransmittanceTableScope::~TransmittanceTableScope() {
  detail::currentTransmittance = previous_;
  detail::currentView = previousView_;
  detail::currentMultiple = previousMultiple_;
}

MultipleScatteringTable bakeMultipleScatteringTable(gpu::SkyParams& p, const TransmittanceTable& transmittance,
                                                    int width, int height) {
  MultipleScatteringTable t;
  const int w = std::max(width, 2);
  t.width = gpu::kMsPlanes * w;  // each row: every plane in turn (gpu::kMsPlanes)
  t.height = std::max(height, 2);
  p.msTableWidth = w;
  p.msTableHeight = t.height;
  t.texels.resize(size_t(t.width) * size_t(t.height));
  const gpu::SkyParams bake = p;
  // The first pass's second order, and f_ms, per texel (the second pass reads them).
  TransmittanceTable second;
  second.width = w;
  second.height = t.height;
  second.texels.resize(size_t(w) * size_t(t.height));
  std::vector<glm::vec3> fraction(second.texels.size());
  // gpu::multipleScatteringBakeSums's and multipleScatteringOrderBakeTexel's arithmetic, with
  // each row's rays (one altitude) prepared once for all its suns instead of once per texel.
  auto prepare = [&](std::vector<gpu::MsRay>& rays, int y) {
    const float h = gpu::multipleScatteringTexelRay(bake, 0, y).y;
    for (int i = 0; i < gpu::kMsZeniths; ++i)
      rays[size_t(i)] = gpu::multipleScatteringRay(bake, h, gpu::multipleScatteringZenith(i));
    return h;
  };
  auto firstPass = [&](int first, int step) {
    const TransmittanceTableScope scope(&transmittance);
    std::vector<gpu::MsRay> rays(static_cast<size_t>(gpu::kMsZeniths));
    for (int y = first; y < t.height; y += step) {
      const float h = prepare(rays, y);
      for (int x = 0; x < w; ++x) {
        const float mu_s = gpu::multipleScatteringTexelRay(bake, x, y).x;
        gpu::MsSums sums = gpu::emptyMsSums();
        for (int i = 0; i < gpu::kMsZeniths; ++i)
          gpu::multipleScatteringAccumulate(bake, rays[size_t(i)], h, gpu::multipleScatteringZenith(i), mu_s,
                                            gpu::multipleScatteringZenithShare(i), sums);
        const size_t row = size_t(y) * size_t(t.width), at = size_t(y) * size_t(w) + size_t(x);
        second.texels[at] = finiteOrZero(sums.second);
        fraction[at] = finiteOrZero(sums.fraction);
        t.texels[row + size_t(w + x)] = finiteOrZero(gpu::multipleScatteringRatio(sums.anisotropic, sums.second));
        t.texels[row + size_t(2 * w + x)] = finiteOrZero(gpu::multipleScatteringRatio(sums.spread, sums.second));
        t.texels[row + size_t(3 * w + x)] = finiteOrZero(gpu::multipleScatteringRatio(sums.sunward, sums.second));
      }
    }
  };
  onEveryCore(firstPass);
  auto secondPass = [&](int first, int step) {
    const TransmittanceTableScope scope(&transmittance);
    detail::currentOrder = &second;
    std::vector<gpu::MsRay> rays(static_cast<size_t>(gpu::kMsZeniths));
    for (int y = first; y < t.height; y += step) {
      const float h = prepare(rays, y);
      for (int x = 0; x < w; ++x) {
        const float mu_s = gpu::multipleScatteringTexelRay(bake, x, y).x;
        glm::vec3 third(0.0f);
        for (int i = 0; i < gpu::kMsZeniths; ++i)
          third += gpu::multipleScatteringOrderAccumulate(bake, rays[size_t(i)], h, gpu::multipleScatteringZenith(i),
                                                          mu_s, gpu::multipleScatteringZenithShare(i));
        const size_t at = size_t(y) * size_t(w) + size_t(x);
        t.texels[size_t(y) * size_t(t.width) + size_t(x)] =
            finiteOrZero(gpu::multipleScatteringTotal(second.texels[at], third, fraction[at]));
      }
    }
    detail::currentOrder = nullptr;
  };
  onEveryCore(secondPass);
  return t;
}

const TransmittanceTable* currentTransmittanceTable() { return detail::currentTransmittance; }

}  // namespace sky

#include "sky_core/lut.h"

#include <cmath>

namespace sky {
namespace {
thread_local const TransmittanceTable* tCurrent = nullptr;
}

TransmittanceTable bakeTransmittanceTable(const gpu::SkyParams& p) {
  TransmittanceTable t;
  t.width = p.transmittanceWidth;
  t.height = p.transmittanceHeight;
  t.texels.resize(size_t(t.width) * size_t(t.height));
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      glm::vec3 v = gpu::transmittanceTableTexel(p, x, y);
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(v[c])) v[c] = 0.0f;
      t.texels[size_t(y) * size_t(t.width) + size_t(x)] = v;
    }
  return t;
}

TransmittanceTableScope::TransmittanceTableScope(const TransmittanceTable* table) : previous_(tCurrent) {
  tCurrent = table;
}
TransmittanceTableScope::~TransmittanceTableScope() { tCurrent = previous_; }

const TransmittanceTable* currentTransmittanceTable() { return tCurrent; }

}  // namespace sky

namespace {
// The model's hook (sky_model.glsl declares it): the current table's texel, clamped to the
// table; with no table (a bug: the lut tier outside an evaluator) a transmittance of 0.
glm::vec3 texelOfCurrent(int x, int y) {
  const sky::TransmittanceTable* t = sky::currentTransmittanceTable();
  if (!t || t->texels.empty()) return glm::vec3(0.0f);
  x = x < 0 ? 0 : (x >= t->width ? t->width - 1 : x);
  y = y < 0 ? 0 : (y >= t->height ? t->height - 1 : y);
  return t->texels[size_t(y) * size_t(t->width) + size_t(x)];
}
}  // namespace

namespace sky::gpu {
Real3 transmittanceTexel(int x, int y) { return texelOfCurrent(x, y); }
}  // namespace sky::gpu
namespace sky::dbl {
Real3 transmittanceTexel(int x, int y) { return Real3(texelOfCurrent(x, y)); }
}  // namespace sky::dbl

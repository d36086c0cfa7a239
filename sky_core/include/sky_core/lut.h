// The lut tier's tables (shaders/sky_model.glsl): the transmittance table T(r, mu) and the
// view table of phase-less single-scattering sums. Both are baked per style on the CPU from
// the shared model's own texel functions, and handed to the model's texel hooks
// (transmittanceTexelMix, viewTableTexel) on the thread that evaluates it.
#pragma once

#include <cassert>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "sky_core/model.h"

namespace sky {

// The default size: measured for Earth (README): <= 0.2 % for the sun >= 5 degrees.
inline constexpr int kDefaultTransmittanceWidth = 256;
inline constexpr int kDefaultTransmittanceHeight = 64;
// The sizes a style may ask for (render.transmittanceTable; style_json.cpp checks them).
inline constexpr int kMinTransmittanceWidth = 16, kMaxTransmittanceWidth = 1024;
inline constexpr int kMinTransmittanceHeight = 4, kMaxTransmittanceHeight = 512;

struct TransmittanceTable {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> texels;  // row-major, row y along r (bottom row = the ground)
};

// Every texel through gpu::transmittanceTableTexel: float, the GPU bake's arithmetic.
// Non-finite texels (none are expected) are stored as 0 so no NaN reaches the table.
TransmittanceTable bakeTransmittanceTable(const gpu::SkyParams& p);

// The view table's sizes (azimuth x zenith angle; the height even, the horizon between its
// halves). Exports and CPU renders: measured within 0.1 % of integrating every direction (README);
// previews: an eighth of the texels, 2.9-degree steps along both axes (the zenith row's, the
// warp's widest), which an edit re-bakes in <= 20 ms on one core of llvmpipe (README) and
// which carry the phase of the default aerosols' peak (previewTableCarriesMiePhase).
inline constexpr int kViewTableWidth = 256, kViewTableHeight = 256;
inline constexpr int kPreviewViewTableWidth = 64, kPreviewViewTableHeight = 128;

struct ViewTable {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> planes[4];  // Rayleigh sums, Mie sums, transmittance, multiple scattering; row-major
};

// Every texel through gpu::viewTableBakeTexel, on every core; reads `transmittance` and, for a
// style with multiple scattering, `multiple` (its psi_ms table, a MultipleScatteringTable below;
// null for one without). p gets the table's size and sun (p.viewTableWidth/Height/MuS) so that
// the model reads it.
ViewTable bakeViewTable(gpu::SkyParams& p, const TransmittanceTable& transmittance,
                        const TransmittanceTable* multiple, int width = kViewTableWidth,
                        int height = kViewTableHeight);

// The multiple-scattering table (sky_model.glsl, "Multiple scattering"): 56 sun zenith cosines
// (-1 .. 1, crowded towards the twilight) x 12 altitudes (0 .. top, crowded towards the ground),
// in gpu::kMsPlanes planes side by side in each row (width 4 x 56): psi_ms, then the second
// order's moments over it. Hillaire's is 32 x 32 (1024 texels); measured against the path
// tracer, the sun's axis is the one that needs texels (sun -2 degrees: 2.8 % RMS with 40
// columns, 1.5 % with 48, 1.1 % with 56) and the altitude's needs few once they crowd the
// ground (12, 16 and 20 rows within 0.1 points; 16 uniform rows 0.5-1 points worse by day);
// 56 x 12 is 672 texels. runtime/three reads the size from here (scripts/build.mjs).
inline constexpr int kMsTableWidth = 56, kMsTableHeight = 12;
using MultipleScatteringTable = TransmittanceTable;

// Both passes of the bake (gpu::multipleScatteringBakeSums, then multipleScatteringOrderBakeTexel)
// on every core; reads `transmittance`.
// p gets the table's size (p.msTableWidth/Height) so that the model reads it.
MultipleScatteringTable bakeMultipleScatteringTable(gpu::SkyParams& p, const TransmittanceTable& transmittance,
                                                    int width = kMsTableWidth, int height = kMsTableHeight);

// Whether two parameter sets bake the same transmittance table (every field its bake reads is
// equal, the size included), and the same view table (those and the view table's own inputs:
// the sun's elevation and illuminance, Mie scattering, the viewer's altitude, the samples).
// An edit that changes none of them (the sun's azimuth, its disk, the ground, the tone map, the
// pattern layer) keeps the tables instead of re-baking them.
bool sameTransmittanceInputs(const gpu::SkyParams& a, const gpu::SkyParams& b);
bool sameViewTableInputs(const gpu::SkyParams& a, const gpu::SkyParams& b);
bool sameMultipleScatteringInputs(const gpu::SkyParams& a, const gpu::SkyParams& b);

// Makes the tables the ones the model reads on this thread while the scope lives (nests).
class TransmittanceTableScope {
 public:
  explicit TransmittanceTableScope(const TransmittanceTable* table, const ViewTable* view = nullptr,
                                   const MultipleScatteringTable* multiple = nullptr);
  ~TransmittanceTableScope();
  TransmittanceTableScope(const TransmittanceTableScope&) = delete;
  TransmittanceTableScope& operator=(const TransmittanceTableScope&) = delete;

 private:
  const TransmittanceTable* previous_;
  const ViewTable* previousView_;
  const MultipleScatteringTable* previousMultiple_;
};

namespace detail {
// What the model's texel hooks (model_float.cpp, model_double.cpp) read: defined inline
// there so that each texel fetch is a load, not a call.
inline thread_local const TransmittanceTable* currentTransmittance = nullptr;
inline thread_local const ViewTable* currentView = nullptr;
inline thread_local const MultipleScatteringTable* currentMultiple = nullptr;

// A table hook read with no table in scope is a bug (the lut tier, or multiple scattering,
// evaluated outside an evaluator's TransmittanceTableScope): debug builds stop there; release
// builds read texels of 0, finite, so no NaN reaches a pixel.
#define AOAS_TABLE_IN_SCOPE(table, what) \
  assert((table) && "the model read the " what " table with none in scope (TransmittanceTableScope)")

// The row of two texels the filter mixes, x0, x1 and y clamped to the table: one table check,
// one row. Null with no table.
inline const glm::vec3* transmittanceRowOfCurrent(int& x0, int& x1, int y) {
  const TransmittanceTable* t = currentTransmittance;
  AOAS_TABLE_IN_SCOPE(t, "transmittance");
  if (!t || t->texels.empty()) return nullptr;
  const int w = t->width;
  x0 = x0 < 0 ? 0 : (x0 >= w ? w - 1 : x0);
  x1 = x1 < 0 ? 0 : (x1 >= w ? w - 1 : x1);
  y = y < 0 ? 0 : (y >= t->height ? t->height - 1 : y);
  return t->texels.data() + size_t(y) * size_t(w);
}
inline glm::vec3 viewTexelOfCurrent(int plane, int x, int y) {
  const ViewTable* t = currentView;
  AOAS_TABLE_IN_SCOPE(t, "view");
  if (!t || plane < 0 || plane > 3 || t->planes[plane].empty()) return glm::vec3(0.0f);
  x = x < 0 ? 0 : (x >= t->width ? t->width - 1 : x);
  y = y < 0 ? 0 : (y >= t->height ? t->height - 1 : y);
  return t->planes[plane][size_t(y) * size_t(t->width) + size_t(x)];
}
// Texels x0 and x1 (clamped) of row y of a plane of the current multiple-scattering table; null
// with no table.
inline const glm::vec3* multipleRowOfCurrent(int plane, int& x0, int& x1, int y) {
  const MultipleScatteringTable* t = currentMultiple;
  AOAS_TABLE_IN_SCOPE(t, "multiple-scattering");
  if (!t || t->texels.empty() || plane < 0 || plane >= gpu::kMsPlanes) return nullptr;
  const int w = t->width / gpu::kMsPlanes;  // a row holds every plane
  x0 = x0 < 0 ? 0 : (x0 >= w ? w - 1 : x0);
  x1 = x1 < 0 ? 0 : (x1 >= w ? w - 1 : x1);
  y = y < 0 ? 0 : (y >= t->height ? t->height - 1 : y);
  return t->texels.data() + size_t(y) * size_t(t->width) + size_t(plane * w);
}
// The multiple-scattering bake's previous order (one plane), while its second pass runs.
inline thread_local const TransmittanceTable* currentOrder = nullptr;
inline glm::vec3 orderTexelOfCurrent(int x, int y) {
  const TransmittanceTable* t = currentOrder;
  AOAS_TABLE_IN_SCOPE(t, "previous scattering order's");
  if (!t || t->texels.empty()) return glm::vec3(0.0f);
  x = x < 0 ? 0 : (x >= t->width ? t->width - 1 : x);
  y = y < 0 ? 0 : (y >= t->height ? t->height - 1 : y);
  return t->texels[size_t(y) * size_t(t->width) + size_t(x)];
}
}  // namespace detail

const TransmittanceTable* currentTransmittanceTable();

}  // namespace sky

// The lut tier's transmittance table (shaders/sky_model.glsl, "The transmittance table"):
// baked per style on the CPU from the shared model's own texel function, and handed to the
// model's transmittanceTexel() hook on the thread that evaluates it.
#pragma once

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

// Makes `table` the one the model reads on this thread while the scope lives (nests).
class TransmittanceTableScope {
 public:
  explicit TransmittanceTableScope(const TransmittanceTable* table);
  ~TransmittanceTableScope();
  TransmittanceTableScope(const TransmittanceTableScope&) = delete;
  TransmittanceTableScope& operator=(const TransmittanceTableScope&) = delete;

 private:
  const TransmittanceTable* previous_;
};

const TransmittanceTable* currentTransmittanceTable();

}  // namespace sky

// The CPU evaluator: a style, a tier, and radiance for any direction. The oneil and
// integrated tiers run the shared model in float (what the GPU computes); the reference
// tier runs the double-precision quadrature. The pattern layer (ambiguity, clouds) runs
// only when the style uses it (patternEnabled), so a clear sky pays nothing for it.
#pragma once

#include <memory>
#include <optional>

#include <glm/glm.hpp>

#include "sky_core/lut.h"
#include "sky_core/model.h"
#include "sky_core/pattern.h"
#include "sky_core/reference.h"
#include "sky_core/style.h"

namespace sky {

class SkyEvaluator;

struct EvaluatorOptions {
  // The tier to evaluate; absent: the style's render.model. Never auto.
  std::optional<ModelTier> tier;
  ReferenceOptions reference{};  // the reference tier's quadrature
  // An evaluator of the same session (e.g. before an edit) that lends its tables when this
  // style bakes the same ones (sameTransmittanceInputs ...): no re-bake.
  const SkyEvaluator* previous = nullptr;
  // false: no lut tables on the CPU (the GPU renderer's evaluator, whose tables live on the
  // GPU; it serves the parameters only, its radiance() is not the lut sky).
  bool cpuTables = true;
};

class SkyEvaluator {
 public:
  // `style` is resolved: neither its tier (nor options.tier) nor its cloud tier is auto
  // (resolveAutoStyle, sky_core/auto_tier.h, chooses them first); an auto one throws
  // std::invalid_argument. Bakes the tables the tier needs.
  explicit SkyEvaluator(const Style& style, const EvaluatorOptions& options = {});
  SkyEvaluator(const Style& style, ModelTier tier) : SkyEvaluator(style, EvaluatorOptions{tier}) {}

  ModelTier tier() const { return tier_; }
  const dbl::SkyParams& params() const { return params_; }
  const gpu::SkyParams& floatParams() const { return floatParams_; }
  // The lut tier's transmittance table (baked at construction), or null for other tiers.
  const TransmittanceTable* transmittanceTable() const { return table_.get(); }
  // The lut tier's view table, or null: each direction is then integrated. Worth its bake
  // (~0.1-0.3 s) only for many directions (a render, an export): enableViewTable bakes it
  // and makes every later lut evaluation one table read. No-op for the other tiers. The GPU
  // renderer reads one only for a clear sky (no ambiguity, no clouds): so does the CPU renderer.
  void enableViewTable(int width = kViewTableWidth, int height = kViewTableHeight);
  const ViewTable* viewTable() const { return view_.get(); }
  // psi_ms, baked at construction when the style asks for multiple scattering, else null.
  const MultipleScatteringTable* multipleScatteringTable() const { return multiple_.get(); }
  // Makes this evaluator's tables the ones the model reads on this thread while the returned
  // scope lives: for code that calls the model's functions (gpu::skyRadiance ...) directly with
  // floatParams() or params().
  [[nodiscard]] TransmittanceTableScope tablesInScope() const {
    return TransmittanceTableScope(table_.get(), view_.get(), multiple_.get());
  }
  // The packed pattern layer, or null when the style uses none.
  const gpu::PatternParams* floatPattern() const { return floatPattern_.get(); }
  // The layer's shadow map (sky_core/pattern.h), baked at construction when the style draws the
  // layer's shadow in the air, else null. Every radiance() reads it.
  const CloudShadowMap* cloudShadowMap() const { return shadowMap_.get(); }

  // Linear radiance along a unit direction in the style frame (+Y up), the viewer at the
  // dome centre (apex = +Y).
  glm::dvec3 radiance(const glm::dvec3& direction) const;

  // The same for a unit float direction, as the GPU computes it (no renormalisation in
  // double): what the CPU export backend calls for every texel.
  glm::vec3 radianceFloat(const glm::vec3& unitDirection) const;

  // Radiance with the AOAS dome mapping: viewer and fragment in dome space.
  glm::dvec3 radianceDome(const glm::dvec3& viewerDome, const glm::dvec3& fragmentDome,
                          const glm::dvec3& domeCentre, const glm::dvec3& domeUp = {0, 1, 0}) const;

 private:
  void setCloudAmbient(dbl::PatternParams& q) const;
  glm::dvec3 radianceWithUp(const glm::dvec3& d, const glm::dvec3& up) const;
  glm::dvec3 referenceWithPattern(const glm::dvec3& d, const glm::dvec3& up) const;

  ModelTier tier_;
  ReferenceOptions referenceOptions_;
  dbl::SkyParams params_;
  gpu::SkyParams floatParams_;
  std::shared_ptr<const TransmittanceTable> table_;         // lut tier only; shared by copies
  std::shared_ptr<const ViewTable> view_;                   // lut tier, on request
  std::shared_ptr<const MultipleScatteringTable> multiple_;  // when the style asks for it
  std::shared_ptr<const dbl::PatternParams> pattern_;       // null: no pattern layer
  std::shared_ptr<const gpu::PatternParams> floatPattern_;  // shared: copies stay cheap (14 KB)
  std::shared_ptr<const CloudShadowMap> shadowMap_;          // when the layer shadows the air
};

}  // namespace sky

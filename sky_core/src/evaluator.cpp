#include "sky_core/evaluator.h"

#include "sky_core/sky_params.h"

namespace sky {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

SkyEvaluator::SkyEvaluator(const Style& style, std::optional<ModelTier> tierOverride, ReferenceOptions referenceOptions)
    : tier_(tierOverride.value_or(style.render.model)), referenceOptions_(referenceOptions) {
  params_ = makeSkyParams(style, tier_);
  // Ground ambient: the irradiance of a sky as bright as its zenith everywhere, pi L_zenith
  // (a deliberately simple stand-in for the hemisphere integral). The zenith ray never
  // meets the ground, so it does not depend on the ambient; the sun disk is left out.
  const glm::dvec3 up(0.0, 1.0, 0.0);
  const glm::dvec3 diskRadiance = params_.sunDiskRadiance;
  params_.sunDiskRadiance = glm::dvec3(0.0);
  floatParams_ = toFloat(params_);
  params_.groundAmbient = radianceWithUp(up, up) * kPi;
  params_.sunDiskRadiance = diskRadiance;
  floatParams_ = toFloat(params_);
}

glm::dvec3 SkyEvaluator::radianceWithUp(const glm::dvec3& d, const glm::dvec3& up) const {
  if (tier_ == ModelTier::Reference) return referenceRadiance(params_, d, up, referenceOptions_);
  return glm::dvec3(gpu::skyRadiance(floatParams_, glm::vec3(d), glm::vec3(up)));
}

glm::dvec3 SkyEvaluator::radiance(const glm::dvec3& direction) const {
  return radianceWithUp(glm::normalize(direction), glm::dvec3(0.0, 1.0, 0.0));
}

glm::vec3 SkyEvaluator::radianceFloat(const glm::vec3& unitDirection) const {
  if (tier_ == ModelTier::Reference)
    return glm::vec3(referenceRadiance(params_, glm::dvec3(unitDirection), glm::dvec3(0.0, 1.0, 0.0), referenceOptions_));
  return gpu::skyRadiance(floatParams_, unitDirection, glm::vec3(0.0f, 1.0f, 0.0f));
}

glm::dvec3 SkyEvaluator::radianceDome(const glm::dvec3& viewerDome, const glm::dvec3& fragmentDome,
                                      const glm::dvec3& domeCentre, const glm::dvec3& domeUp) const {
  if (tier_ == ModelTier::Reference) {
    const glm::dvec3 apex = dbl::domeApex(viewerDome, domeCentre, domeUp);
    return referenceRadiance(params_, dbl::domeViewDirection(viewerDome, fragmentDome, apex), apex, referenceOptions_);
  }
  // Dome positions are taken in double and differenced before going to float, so a dome
  // far from the origin loses no precision in the direction.
  const glm::dvec3 apex = dbl::domeApex(viewerDome, domeCentre, domeUp);
  const glm::dvec3 d = dbl::domeViewDirection(viewerDome, fragmentDome, apex);
  return glm::dvec3(gpu::skyRadiance(floatParams_, glm::vec3(d), glm::vec3(apex)));
}

}  // namespace sky

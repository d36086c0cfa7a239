#include "sky_core/evaluator.h"

#include <stdexcept>

#include "sky_core/sky_params.h"

namespace sky {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

SkyEvaluator::SkyEvaluator(const Style& styleIn, const EvaluatorOptions& options)
    : tier_(options.tier.value_or(styleIn.render.model)), referenceOptions_(options.reference) {
  // Choosing an auto tier is the caller's policy (resolveAutoStyle). A cloud tier of auto on a
  // style that marches no cloud layer has nothing to choose: it is the top tier, as
  // chooseAutoCloudTier says.
  const bool marchesLayer = cloudsEnabled(styleIn) && styleIn.clouds.projection == CloudProjection::Layer;
  if (tier_ == ModelTier::Auto || (styleIn.render.cloudTier == CloudTier::Auto && marchesLayer))
    throw std::invalid_argument("SkyEvaluator: the style's auto tiers are chosen first (resolveAutoStyle)");
  Style withTopCloudTier;
  if (styleIn.render.cloudTier == CloudTier::Auto) {
    withTopCloudTier = styleIn;
    withTopCloudTier.render.cloudTier = CloudTier::Full;
  }
  const Style& style = styleIn.render.cloudTier == CloudTier::Auto ? withTopCloudTier : styleIn;
  const SkyEvaluator* previous = options.previous;
  const bool cpuTables = options.cpuTables;
  params_ = makeSkyParams(style, tier_);
  // Multiple scattering needs its table on the CPU whichever tier (and whichever backend: the
  // ground ambient below reads it), and that table the transmittance table.
  const bool multiple = tier_ != ModelTier::Reference && params_.multipleScattering > 0.0;
  if ((tier_ == ModelTier::Lut && cpuTables) || multiple) {
    const gpu::SkyParams f = toFloat(params_);
    if (previous && previous->table_ && sameTransmittanceInputs(previous->floatParams_, f))
      table_ = previous->table_;
    else
      table_ = std::make_shared<const TransmittanceTable>(bakeTransmittanceTable(f));
  }
  if (multiple) {
    gpu::SkyParams f = toFloat(params_);
    if (previous && previous->multiple_ && sameMultipleScatteringInputs(previous->floatParams_, f))
      multiple_ = previous->multiple_;
    else
      multiple_ = std::make_shared<const MultipleScatteringTable>(bakeMultipleScatteringTable(f, *table_));
    params_.msTableWidth = multiple_->width / gpu::kMsPlanes;  // a row holds every plane (lut.h)
    params_.msTableHeight = multiple_->height;
  }
  // Ground ambient: the irradiance of a sky as bright as its zenith everywhere, pi L_zenith
  // (a deliberately simple stand-in for the hemisphere integral). The zenith ray never
  // meets the ground, so it does not depend on the ambient; the sun disk is left out. The lut
  // tier's zenith is integrated with a light loop instead of its table (the integrated tier
  // with 128 sun samples: at the integrated tier's default, 16, twilight's zenith is ~1 % off
  // and the -6 degree band fails lut's accuracy test), so that an evaluator without CPU tables,
  // the GPU renderer's, has the same ambient as the CPU renderer's.
  const glm::dvec3 up(0.0, 1.0, 0.0);
  const glm::dvec3 diskRadiance = params_.sunDiskRadiance;
  params_.sunDiskRadiance = glm::dvec3(0.0);
  floatParams_ = toFloat(params_);
  if (tier_ == ModelTier::Lut) {
    gpu::SkyParams zenith = floatParams_;
    zenith.model = gpu::kModelIntegrated;
    zenith.lightSamples = 128;
    const TransmittanceTableScope scope(table_.get(), nullptr, multiple_.get());
    params_.groundAmbient = glm::dvec3(gpu::skyRadiance(zenith, glm::vec3(up), glm::vec3(up))) * kPi;
  } else {
    params_.groundAmbient = radianceWithUp(up, up) * kPi;
  }
  params_.sunDiskRadiance = diskRadiance;
  floatParams_ = toFloat(params_);
  // The clouds read the (unpatterned) ambient above as their skylight, so the pattern
  // layer is set up last.
  if (patternEnabled(style)) {
    dbl::PatternParams q = makePatternParams(style);
    if (q.cloudProjection == dbl::kCloudProjectionLayer) setCloudAmbient(q);
    pattern_ = std::make_shared<const dbl::PatternParams>(q);
    floatPattern_ = std::make_shared<const gpu::PatternParams>(toFloat(*pattern_));
    if (cloudAirShadowEnabled(*floatPattern_))
      shadowMap_ = cloudShadowMapFor(floatParams_, *floatPattern_);
  }
}

// The layer's skylight: the sky's mean radiance over the upper and the lower hemisphere, seen
// from the layer's middle (this tier, no sun disk, no pattern), 48 directions each in equal
// solid angles. CPU and GPU read the same two colours (the GPU's pattern block is this one).
void SkyEvaluator::setCloudAmbient(dbl::PatternParams& q) const {
  gpu::SkyParams at = floatParams_;
  at.viewerAltitude = float(std::max(q.cloudBaseKm + 0.5 * q.cloudThicknessKm, 0.0));
  at.sunDiskRadiance = glm::vec3(0.0f);
  const TransmittanceTableScope scope(table_.get(), nullptr, multiple_.get());
  if (tier_ == ModelTier::Lut) at.model = gpu::kModelIntegrated;  // the view table is the viewer's, not the layer's
  constexpr int kRings = 4, kAzimuths = 12;
  glm::dvec3 top(0.0), bottom(0.0);
  for (int i = 0; i < kRings; ++i)
    for (int j = 0; j < kAzimuths; ++j) {
      const double mu = (double(i) + 0.5) / kRings, phi = 2.0 * kPi * (double(j) + 0.5) / kAzimuths;
      const double s = std::sqrt(1.0 - mu * mu);
      const glm::vec3 up(0.0f, 1.0f, 0.0f);
      top += glm::dvec3(gpu::skyRadiance(at, glm::vec3(float(s * std::cos(phi)), float(mu), float(s * std::sin(phi))), up));
      bottom += glm::dvec3(gpu::skyRadiance(at, glm::vec3(float(s * std::cos(phi)), float(-mu), float(s * std::sin(phi))), up));
    }
  q.cloudAmbientTop = glm::dvec4(top / double(kRings * kAzimuths), 0.0);
  q.cloudAmbientBottom = glm::dvec4(bottom / double(kRings * kAzimuths), 0.0);
}

void SkyEvaluator::enableViewTable(int width, int height) {
  if (tier_ != ModelTier::Lut || !table_) return;
  view_ = std::make_shared<const ViewTable>(bakeViewTable(floatParams_, *table_, multiple_.get(), width, height));
}

glm::dvec3 SkyEvaluator::referenceWithPattern(const glm::dvec3& d, const glm::dvec3& up) const {
  // The reference sky seen through the same pattern: the atmosphere at the perturbed
  // direction without its disk, the disk at d itself, then the cloud layer at d.
  const dbl::PatternParams& q = *pattern_;
  dbl::SkyParams noDisk = params_;
  noDisk.sunDiskRadiance = glm::dvec3(0.0);
  const glm::dvec3 sky = q.ambiguityRadius > 0.0
                             ? referenceRadiance(noDisk, dbl::ambiguousDirection(q, d), up, referenceOptions_)
                             : referenceRadiance(noDisk, d, up, referenceOptions_);
  glm::dvec3 L = sky + dbl::unperturbedSunDisk(params_, d, up);
  if (q.cloudsEnabled != 0 && q.cloudProjection == dbl::kCloudProjectionLayer) {
    const dbl::CloudVolume v = dbl::cloudLayerVolume(params_, q, d, up);
    if (v.alpha > 0.0 || v.skyShadow < 1.0) L = dbl::compositeCloudVolume(params_, d, up, L, v);
    return glm::max(L, glm::dvec3(0.0));
  }
  const dbl::CloudLayer c = dbl::cloudLayer(params_, q, d, up);
  if (c.alpha > 0.0) L = dbl::compositeCloudLayer(L, c);
  return glm::max(L, glm::dvec3(0.0));
}

glm::dvec3 SkyEvaluator::radianceWithUp(const glm::dvec3& d, const glm::dvec3& up) const {
  const TransmittanceTableScope scope(table_.get(), view_.get(), multiple_.get());
  const CloudShadowMapScope shadows(shadowMap_.get());
  if (tier_ == ModelTier::Reference)
    return pattern_ ? referenceWithPattern(d, up) : referenceRadiance(params_, d, up, referenceOptions_);
  if (floatPattern_)
    return glm::dvec3(gpu::patternedSkyRadiance(floatParams_, *floatPattern_, glm::vec3(d), glm::vec3(up)));
  return glm::dvec3(gpu::skyRadiance(floatParams_, glm::vec3(d), glm::vec3(up)));
}

glm::dvec3 SkyEvaluator::radiance(const glm::dvec3& direction) const {
  return radianceWithUp(glm::normalize(direction), glm::dvec3(0.0, 1.0, 0.0));
}

glm::vec3 SkyEvaluator::radianceFloat(const glm::vec3& unitDirection) const {
  if (tier_ == ModelTier::Reference) return glm::vec3(radianceWithUp(glm::dvec3(unitDirection), {0.0, 1.0, 0.0}));
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  const TransmittanceTableScope scope(table_.get(), view_.get(), multiple_.get());
  const CloudShadowMapScope shadows(shadowMap_.get());
  if (floatPattern_) return gpu::patternedSkyRadiance(floatParams_, *floatPattern_, unitDirection, up);
  return gpu::skyRadiance(floatParams_, unitDirection, up);
}

glm::dvec3 SkyEvaluator::radianceDome(const glm::dvec3& viewerDome, const glm::dvec3& fragmentDome,
                                      const glm::dvec3& domeCentre, const glm::dvec3& domeUp) const {
  // Dome positions are taken in double and differenced before going to float, so a dome
  // far from the origin loses no precision in the direction.
  const glm::dvec3 apex = dbl::domeApex(viewerDome, domeCentre, domeUp);
  return radianceWithUp(dbl::domeViewDirection(viewerDome, fragmentDome, apex), apex);
}

}  // namespace sky

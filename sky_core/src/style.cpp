#include "sky_core/style.h"

namespace sky {

TierDefaults tierDefaults(ModelTier tier) {
  switch (tier) {
    case ModelTier::ONeil: return kOneilDefaults;
    case ModelTier::Integrated: return kIntegratedDefaults;
    case ModelTier::Reference: return kReferenceDefaults;
    case ModelTier::Lut: return kLutDefaults;
    case ModelTier::Auto: return kLutDefaults;  // resolved to a tier before use
  }
  return kOneilDefaults;
}

const char* toString(ModelTier tier) {
  switch (tier) {
    case ModelTier::ONeil: return "oneil";
    case ModelTier::Integrated: return "integrated";
    case ModelTier::Reference: return "reference";
    case ModelTier::Lut: return "lut";
    case ModelTier::Auto: return "auto";
  }
  return "oneil";
}

const char* toString(CloudTier tier) {
  switch (tier) {
    case CloudTier::Full: return "full";
    case CloudTier::Balanced: return "balanced";
    case CloudTier::Fast: return "fast";
    case CloudTier::Auto: return "auto";
  }
  return "full";
}

std::optional<ModelTier> parseModelTier(const std::string& s) {
  if (s == "oneil") return ModelTier::ONeil;
  if (s == "integrated") return ModelTier::Integrated;
  if (s == "reference") return ModelTier::Reference;
  if (s == "lut") return ModelTier::Lut;
  if (s == "auto") return ModelTier::Auto;
  return std::nullopt;
}

}  // namespace sky

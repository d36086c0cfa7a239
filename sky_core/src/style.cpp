#include "sky_core/style.h"

namespace sky {

TierDefaults tierDefaults(ModelTier tier) {
  switch (tier) {
    case ModelTier::ONeil: return {5, 1};         // light path is analytic in this tier
    case ModelTier::Integrated: return {32, 12};
    case ModelTier::Reference: return {64, 16};   // Gauss-Legendre segments of 8 nodes
  }
  return {5, 1};
}

const char* toString(ModelTier tier) {
  switch (tier) {
    case ModelTier::ONeil: return "oneil";
    case ModelTier::Integrated: return "integrated";
    case ModelTier::Reference: return "reference";
  }
  return "oneil";
}

std::optional<ModelTier> parseModelTier(const std::string& s) {
  if (s == "oneil") return ModelTier::ONeil;
  if (s == "integrated") return ModelTier::Integrated;
  if (s == "reference") return ModelTier::Reference;
  return std::nullopt;
}

}  // namespace sky

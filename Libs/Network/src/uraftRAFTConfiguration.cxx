#include "uraftRAFTConfiguration.h"

#include <stdexcept>

namespace uraft
{

std::string
ToString(RAFTVariant variant)
{
  return variant == RAFTVariant::Small ? "small" : "full";
}

RAFTVariant
ParseRAFTVariant(const std::string & name)
{
  if (name == "small")
  {
    return RAFTVariant::Small;
  }
  if (name == "full")
  {
    return RAFTVariant::Full;
  }
  throw std::invalid_argument("unknown RAFT variant '" + name + "' (expected small or full)");
}

RAFTConfiguration
RAFTConfiguration::For(RAFTVariant variant)
{
  RAFTConfiguration configuration;
  configuration.variant = variant;
  if (variant == RAFTVariant::Full)
  {
    configuration.featureDimension = 256;
    configuration.hiddenDimension = 128;
    configuration.contextDimension = 128;
    configuration.correlationRadius = 4;
  }
  return configuration;
}

} // namespace uraft

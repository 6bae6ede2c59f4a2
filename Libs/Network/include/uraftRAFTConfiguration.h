#ifndef uraftRAFTConfiguration_h
#define uraftRAFTConfiguration_h

#include <string>

namespace uraft
{

/** The two RAFT variants of Teed & Deng (2020). */
enum class RAFTVariant
{
  Small, ///< bottleneck encoder, 128-d features, radius 3, ConvGRU(96), bilinear x8 upsampling (~1.0 M parameters)
  Full   ///< residual encoder, 256-d features, radius 4, separable ConvGRU(128), convex upsampling (~5.3 M)
};

std::string ToString(RAFTVariant variant);
/** "small" or "full"; throws std::invalid_argument otherwise. */
RAFTVariant ParseRAFTVariant(const std::string & name);

/** Sizes of one RAFT variant; everything the network's layers depend on. */
struct RAFTConfiguration
{
  RAFTVariant variant = RAFTVariant::Small;
  int inputChannels = 1; ///< grayscale ultrasound
  int featureDimension = 128;
  int hiddenDimension = 96;
  int contextDimension = 64;
  int correlationLevels = 4;
  int correlationRadius = 3;

  static RAFTConfiguration For(RAFTVariant variant);
  /** Channels of the correlation lookup fed to the update block. */
  int CorrelationChannels() const
  {
    return correlationLevels * (2 * correlationRadius + 1) * (2 * correlationRadius + 1);
  }
};

} // namespace uraft

#endif

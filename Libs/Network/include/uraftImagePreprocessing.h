#ifndef uraftImagePreprocessing_h
#define uraftImagePreprocessing_h

#include <torch/torch.h>

#include <array>

namespace uraft
{

/** Percentiles that map to -1 and 1; robust to scanner gain, bright specular lines and dark shadows. */
struct IntensityNormalization
{
  double lowerPercentile = 1.0;
  double upperPercentile = 99.0;
};

/** Maps each image of (N, C, H, W) linearly so its lower/upper percentiles go to -1/1 (values beyond are kept).
 *  NaNs become the lower percentile; a constant image becomes zeros. */
torch::Tensor NormalizeIntensity(const torch::Tensor & images, const IntensityNormalization & normalization = {});

/** Replicate-pads (N, C, H, W) at the bottom and right to multiples of `multiple`. */
struct Padding
{
  int64_t bottom = 0;
  int64_t right = 0;
};
torch::Tensor PadToMultiple(const torch::Tensor & images, int64_t multiple, Padding & padding);
torch::Tensor Unpad(const torch::Tensor & images, const Padding & padding);

} // namespace uraft

#endif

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

/** Bilinear resampling of (N, C, H, W) images to height x width with pixel centres aligned (the corners of the
 *  first and last pixels coincide), antialiased when it shrinks. */
torch::Tensor ResizeImages(const torch::Tensor & images, int64_t height, int64_t width);

/** Resamples (N, 2, H, W) flows in pixels (x then y) to height x width as ResizeImages does and rescales their
 *  vectors to the new pixel size, so that they describe the same motion on the new grid. */
torch::Tensor ResizeFlows(const torch::Tensor & flows, int64_t height, int64_t width);

} // namespace uraft

#endif

#include "uraftForwardBackwardConfidence.h"

#include "uraftSpatialTransformer.h"
#include "uraftTensorImageBridge.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace uraft
{

torch::Tensor
ForwardBackwardConfidence(const torch::Tensor & forward, const torch::Tensor & backward)
{
  if (forward.dim() != 3 || forward.size(0) != 2 || forward.sizes() != backward.sizes())
  {
    throw std::invalid_argument("forward and backward flows must be (2, H, W) of one size");
  }
  torch::NoGradGuard noGradient;
  const auto backwardAtTarget = WarpImage(backward.unsqueeze(0), forward.unsqueeze(0)).squeeze(0);
  const auto mismatch = (forward + backwardAtTarget).pow(2).sum(0);
  const auto tolerance =
    ConfidenceTolerance::Alpha * (forward.pow(2).sum(0) + backwardAtTarget.pow(2).sum(0)) + ConfidenceTolerance::Beta;
  // Where x + u_f(x) leaves the image the backward field says nothing: no confidence.
  return torch::exp(-mismatch / tolerance) * InsideFrameMask(forward.unsqueeze(0))[0][0];
}

ImageType::Pointer
TextureConfidence(const ImageType * fixed)
{
  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  const cv::Mat image(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_32FC1,
                      const_cast<float *>(fixed->GetBufferPointer()));
  cv::Mat mean, meanOfSquares;
  cv::GaussianBlur(image, mean, cv::Size(0, 0), 3.0);
  cv::GaussianBlur(image.mul(image), meanOfSquares, cv::Size(0, 0), 3.0);
  cv::Mat variance = cv::max(meanOfSquares - mean.mul(mean), 0.0);
  std::vector<float> values(variance.begin<float>(), variance.end<float>());
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  const double tau2 = std::max(1e-12, 0.02 * static_cast<double>(values[values.size() / 2]));
  auto texture = ImageType::New();
  texture->CopyInformation(fixed);
  texture->SetRegions(fixed->GetLargestPossibleRegion());
  texture->Allocate();
  // The Mat's rows are contiguous, as the image's.
  std::transform(variance.begin<float>(), variance.end<float>(), texture->GetBufferPointer(),
                 [tau2](float v) { return static_cast<float>(v / (v + tau2)); });
  return texture;
}

ImageType::Pointer
FieldConfidence(const ImageType * fixed, const torch::Tensor & forward, const torch::Tensor & backward)
{
  return TensorToImage(ForwardBackwardConfidence(forward, backward) * ImageToTensor(TextureConfidence(fixed)), fixed);
}

} // namespace uraft

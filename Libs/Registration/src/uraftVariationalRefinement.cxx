#include "uraftVariationalRefinement.h"

#include "uraftImagePreprocessing.h"
#include "uraftTensorImageBridge.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace uraft
{
namespace
{

/** The image's pixels, smoothed and mapped to 8 bits by its 1st and 99th percentiles (NormalizeIntensity's
 *  [-1, 1], saturated beyond). */
cv::Mat
ToNormalizedGray8(const ImageType * image, double smoothingSigma)
{
  const auto size = image->GetBufferedRegion().GetSize();
  const cv::Mat pixels(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_32FC1,
                       const_cast<float *>(image->GetBufferPointer()));
  cv::Mat smoothed; // never the image's own buffer, which it wraps
  if (smoothingSigma > 0.0)
  {
    cv::GaussianBlur(pixels, smoothed, cv::Size(), smoothingSigma, smoothingSigma, cv::BORDER_REPLICATE);
  }
  else
  {
    smoothed = pixels;
  }
  const auto normalized =
    NormalizeIntensity(torch::from_blob(smoothed.ptr<float>(), { 1, 1, smoothed.rows, smoothed.cols })).contiguous();
  const cv::Mat unit(smoothed.rows, smoothed.cols, CV_32FC1, normalized.data_ptr<float>());
  cv::Mat gray;
  unit.convertTo(gray, CV_8UC1, 127.5, 127.5); // saturates
  return gray;
}

/** A Gaussian pyramid, finest level first, of up to `levels` levels of at least 16 pixels a side. */
std::vector<cv::Mat>
Pyramid(const cv::Mat & image, int levels)
{
  std::vector<cv::Mat> pyramid{ image };
  while (static_cast<int>(pyramid.size()) < levels && std::min(pyramid.back().rows, pyramid.back().cols) >= 32)
  {
    cv::Mat coarser;
    cv::pyrDown(pyramid.back(), coarser);
    pyramid.push_back(coarser);
  }
  return pyramid;
}

} // namespace

torch::Tensor
RefineFlow(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow,
           const VariationalRefinementParameters & parameters)
{
  const auto size = fixed->GetBufferedRegion().GetSize();
  const int height = static_cast<int>(size[1]);
  const int width = static_cast<int>(size[0]);
  if (moving->GetBufferedRegion().GetSize() != size || flow.dim() != 3 || flow.size(0) != 2 ||
      flow.size(1) != height || flow.size(2) != width)
  {
    throw std::invalid_argument("variational refinement: the fixed image, moving image and field differ in size");
  }
  // A copy: the refinement writes into it.
  auto refined = flow.to(torch::kCPU, torch::kFloat).clone(torch::MemoryFormat::Contiguous);
  if (parameters.fixedPointIterations > 0)
  {
    cv::Mat flowX(height, width, CV_32FC1, refined[0].data_ptr<float>());
    cv::Mat flowY(height, width, CV_32FC1, refined[1].data_ptr<float>());
    auto refinement = cv::VariationalRefinement::create();
    refinement->setFixedPointIterations(parameters.fixedPointIterations);
    refinement->setSorIterations(parameters.sorIterations);
    refinement->setAlpha(parameters.smoothnessWeight);
    refinement->setDelta(parameters.intensityWeight);
    refinement->setGamma(parameters.gradientWeight);

    const double sigma = parameters.speckleSmoothingSigma;
    const auto fixedPyramid = Pyramid(ToNormalizedGray8(fixed, sigma), parameters.pyramidLevels);
    const auto movingPyramid = Pyramid(ToNormalizedGray8(moving, sigma), parameters.pyramidLevels);
    // Coarse to fine, each level adds the correction it finds (upsampled) to the full-resolution flow: the finer
    // levels start nearer, and the detail of the network's flow is kept.
    for (auto level = static_cast<int>(fixedPyramid.size()) - 1; level >= 0; --level)
    {
      const double scale = std::ldexp(1.0, -level);
      cv::Mat startX, startY;
      cv::resize(flowX, startX, fixedPyramid[level].size(), 0, 0, cv::INTER_AREA);
      cv::resize(flowY, startY, fixedPyramid[level].size(), 0, 0, cv::INTER_AREA);
      startX *= scale;
      startY *= scale;
      cv::Mat refinedX = startX.clone();
      cv::Mat refinedY = startY.clone();
      refinement->calcUV(fixedPyramid[level], movingPyramid[level], refinedX, refinedY);
      cv::Mat correctionX, correctionY;
      cv::resize(refinedX - startX, correctionX, flowX.size(), 0, 0, cv::INTER_LINEAR);
      cv::resize(refinedY - startY, correctionY, flowY.size(), 0, 0, cv::INTER_LINEAR);
      flowX += correctionX / scale; // in place: the Mats share the tensor's memory
      flowY += correctionY / scale;
    }
  }
  return refined;
}

DisplacementFieldType::Pointer
RefineDisplacementField(const ImageType * fixed, const ImageType * moving, const DisplacementFieldType * field,
                        const VariationalRefinementParameters & parameters)
{
  return FlowToDisplacementField(RefineFlow(fixed, moving, DisplacementFieldToFlow(field), parameters), field);
}

} // namespace uraft

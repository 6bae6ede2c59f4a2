#include "uraftVariationalRefinement.h"

#include "uraftRefinementImages.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace uraft
{
namespace
{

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
  RequireOneSize(fixed, moving, flow, "variational refinement");
  RunOpenCVOnLibTorchThreads();
  const int height = static_cast<int>(flow.size(1));
  const int width = static_cast<int>(flow.size(2));
  auto refined = WritableFlowCopy(flow);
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

} // namespace uraft

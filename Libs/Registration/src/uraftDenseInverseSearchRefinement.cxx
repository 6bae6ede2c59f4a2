#include "uraftDenseInverseSearchRefinement.h"

#include "uraftRefinementImages.h"

#include <opencv2/video/tracking.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace uraft
{

torch::Tensor
RefineFlow(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow,
           const DenseInverseSearchParameters & parameters)
{
  RequireOneSize(fixed, moving, flow, "dense inverse search");
  if (parameters.preset < cv::DISOpticalFlow::PRESET_ULTRAFAST || parameters.preset > cv::DISOpticalFlow::PRESET_MEDIUM)
  {
    throw std::invalid_argument("dense inverse search: unknown preset " + std::to_string(parameters.preset) +
                                " (expected 0, 1 or 2)");
  }
  auto search = cv::DISOpticalFlow::create(parameters.preset);
  if (parameters.finestScale >= 0)
  {
    search->setFinestScale(parameters.finestScale);
  }

  const int height = static_cast<int>(flow.size(1));
  const int width = static_cast<int>(flow.size(2));
  auto refined = WritableFlowCopy(flow);
  std::vector<cv::Mat> components{ cv::Mat(height, width, CV_32FC1, refined[0].data_ptr<float>()),
                                   cv::Mat(height, width, CV_32FC1, refined[1].data_ptr<float>()) };
  // DIS takes its start interleaved, and refines a flow of the images' size and type that it is given.
  cv::Mat interleaved;
  cv::merge(components, interleaved);
  search->calc(ToNormalizedGray8(fixed, 0.0), ToNormalizedGray8(moving, 0.0), interleaved);
  cv::split(interleaved, components.data()); // into the tensor's memory: the Mats already have the size and type
  return refined;
}

} // namespace uraft

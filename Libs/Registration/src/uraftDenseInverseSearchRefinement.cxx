#include "uraftDenseInverseSearchRefinement.h"

#include "uraftRefinementImages.h"

#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace uraft
{
namespace
{
const char * const PresetNames[] = { "ultrafast", "fast", "medium" }; // cv::DISOpticalFlow::PRESET_* order
}

int
ParseDenseInverseSearchPreset(const std::string & name)
{
  for (int preset = 0; preset < static_cast<int>(std::size(PresetNames)); ++preset)
  {
    if (name == PresetNames[preset])
    {
      return preset;
    }
  }
  throw std::invalid_argument("unknown dense inverse search preset '" + name + "' (expected ultrafast, fast or medium)");
}

std::string
DenseInverseSearchPresetName(int preset)
{
  return preset >= 0 && preset < static_cast<int>(std::size(PresetNames)) ? std::string(PresetNames[preset])
                                                                         : std::to_string(preset);
}

torch::Tensor
RefineFlow(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow,
           const DenseInverseSearchParameters & parameters)
{
  RequireOneSize(fixed, moving, flow, "dense inverse search");
  RunOpenCVOnLibTorchThreads();
  if (parameters.preset < cv::DISOpticalFlow::PRESET_ULTRAFAST || parameters.preset > cv::DISOpticalFlow::PRESET_MEDIUM)
  {
    throw std::invalid_argument("dense inverse search: unknown preset " + std::to_string(parameters.preset) +
                                " (expected 0, 1 or 2)");
  }
  const int height = static_cast<int>(flow.size(1));
  const int width = static_cast<int>(flow.size(2));
  if (std::min(height, width) < 16)
  {
    throw std::invalid_argument("dense inverse search: images need at least 16 x 16 pixels");
  }
  auto search = cv::DISOpticalFlow::create(parameters.preset);
  if (parameters.finestScale >= 0)
  {
    search->setFinestScale(parameters.finestScale);
  }
  if (parameters.gradientDescentIterations < 0)
  {
    throw std::invalid_argument("dense inverse search: negative number of gradient-descent iterations");
  }
  if (parameters.gradientDescentIterations > 0)
  {
    search->setGradientDescentIterations(parameters.gradientDescentIterations);
  }
  // DIS picks its coarsest level from the image size (as below, for its 8-pixel patches) and searches no level
  // at all when that lies under the finest one, as it does for small images: start from the coarsest then.
  const double patch = search->getPatchSize();
  const int coarsest = std::min(static_cast<int>(std::log2(std::max(height, width) / (4.0 * patch)) + 0.5),
                                static_cast<int>(std::log2(std::min(height, width) / patch)));
  search->setFinestScale(std::min(search->getFinestScale(), coarsest));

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

#include "uraftRegistrationMethodFactories.h"

#include "uraftImageIO.h"
#include "uraftTensorImageBridge.h"

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include <stdexcept>

namespace uraft
{
namespace
{

/** The image as 8-bit gray, its values saturated to 0..255 as B-mode frames already are (OpenCV's flows take
 *  8-bit images). */
cv::Mat ToGray8(const ImageType * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  const cv::Mat pixels(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_32FC1,
                       const_cast<float *>(image->GetBufferPointer()));
  cv::Mat gray;
  pixels.convertTo(gray, CV_8UC1); // saturates and rounds
  return gray;
}

/** An OpenCV flow of both frames on the fixed grid (pixels, x then y: fixed(x) ~ moving(x + p)), started from
 *  `initial` when given, returned as the field in mm. */
template <typename ComputeFlow>
DisplacementFieldType::Pointer RegisterWithOpenCVFlow(const ImageType * fixed, const ImageType * moving,
                                                      const DisplacementFieldType * initial,
                                                      const ComputeFlow & computeFlow)
{
  const ImageType::Pointer resampled = ResampleOntoGrid(moving, fixed);
  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  const int height = static_cast<int>(size[1]);
  const int width = static_cast<int>(size[0]);
  if (initial && initial->GetLargestPossibleRegion().GetSize() != size)
  {
    throw std::invalid_argument("the initial field must lie on the fixed image's grid");
  }
  torch::Tensor flow = initial ? DisplacementFieldToFlow(initial).contiguous() : torch::zeros({ 2, height, width });
  std::vector<cv::Mat> components{ cv::Mat(height, width, CV_32FC1, flow[0].data_ptr<float>()),
                                   cv::Mat(height, width, CV_32FC1, flow[1].data_ptr<float>()) };
  cv::Mat interleaved;
  if (initial)
  {
    cv::merge(components, interleaved);
  }
  computeFlow(ToGray8(fixed), ToGray8(resampled), interleaved);
  cv::split(interleaved, components.data()); // into the tensor's memory
  return FlowToDisplacementField(flow, fixed);
}

/** cv::DISOpticalFlow, preset medium; calc(fixed, moving) gives fixed(x) ~ moving(x + flow(x)). */
class DISMethod : public RegistrationMethod
{
public:
  DISMethod()
    : m_Flow(cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM))
  {}

  DisplacementFieldType::Pointer Register(const ImageType * fixed, const ImageType * moving,
                                          const DisplacementFieldType * initial) override
  {
    // DIS refines a flow of the images' size and type that it is given.
    return RegisterWithOpenCVFlow(fixed, moving, initial, [this](const cv::Mat & f, const cv::Mat & m, cv::Mat & flow) {
      m_Flow->calc(f, m, flow);
    });
  }

  std::unique_ptr<RegistrationMethod> Clone(int) const override { return std::make_unique<DISMethod>(); }

private:
  cv::Ptr<cv::DISOpticalFlow> m_Flow;
};

/** cv::calcOpticalFlowFarneback with a Gaussian window wide enough for speckle. */
class FarnebackMethod : public RegistrationMethod
{
public:
  DisplacementFieldType::Pointer Register(const ImageType * fixed, const ImageType * moving,
                                          const DisplacementFieldType * initial) override
  {
    const int flags = cv::OPTFLOW_FARNEBACK_GAUSSIAN | (initial ? cv::OPTFLOW_USE_INITIAL_FLOW : 0);
    return RegisterWithOpenCVFlow(fixed, moving, initial, [flags](const cv::Mat & f, const cv::Mat & m, cv::Mat & flow) {
      cv::calcOpticalFlowFarneback(f, m, flow, /*pyr_scale=*/0.5, /*levels=*/4, /*winsize=*/21, /*iterations=*/5,
                                   /*poly_n=*/7, /*poly_sigma=*/1.5, flags);
    });
  }

  std::unique_ptr<RegistrationMethod> Clone(int) const override { return std::make_unique<FarnebackMethod>(); }
};

} // namespace

std::unique_ptr<RegistrationMethod>
CreateDISMethod()
{
  return std::make_unique<DISMethod>();
}

std::unique_ptr<RegistrationMethod>
CreateFarnebackMethod()
{
  return std::make_unique<FarnebackMethod>();
}

} // namespace uraft

#include "uraftRegistrationMethodFactories.h"

#include "itkURAFTImageRegistrationFilter.h"

#include <algorithm>
#include <thread>

namespace uraft
{
namespace
{

/** itk::URAFTImageRegistrationFilter over one loaded network. */
class URAFTMethod : public RegistrationMethod
{
public:
  URAFTMethod(const URAFTSettings & settings, std::shared_ptr<FlowEstimator> estimator)
    : m_Settings(settings)
    , m_Estimator(std::move(estimator))
  {}

  DisplacementFieldType::Pointer Register(const ImageType * fixed, const ImageType * moving,
                                          const DisplacementFieldType * initial) override
  {
    using FilterType = itk::URAFTImageRegistrationFilter<ImageType, ImageType, DisplacementFieldType>;
    auto filter = FilterType::New();
    filter->SetFixedImage(fixed);
    filter->SetMovingImage(moving);
    if (initial)
    {
      filter->SetInitialDisplacementField(initial);
    }
    filter->SetSettings(m_Settings);
    filter->SetFlowEstimator(m_Estimator);
    if (GetProgressObserver())
    {
      filter->AddObserver(itk::ProgressEvent(), GetProgressObserver());
    }
    filter->Update();
    DisplacementFieldType::Pointer field = filter->GetOutput();
    field->DisconnectPipeline();
    return field;
  }

  // One 256 x 256 frame keeps two cores only partly busy (its small convolutions and the refinement's patch search
  // do not divide well): on the CPU, one frame per thread, up to 8 at once. A GPU takes one frame at a time.
  unsigned int ConcurrentFrames(int threads) const override
  {
    if (!m_Estimator->Device().is_cpu())
    {
      return 1;
    }
    const int available = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return static_cast<unsigned int>(std::clamp(available, 1, 8));
  }

  std::unique_ptr<RegistrationMethod> Clone(int threads) const override
  {
    // Its own estimator state (the reference's encoding, the calibration) over the same network.
    URAFTSettings settings = m_Settings;
    settings.threads = threads;
    auto copy = std::make_unique<URAFTMethod>(
      settings, std::make_shared<FlowEstimator>(m_Estimator->GetModel(), m_Estimator->Device()));
    copy->SetProgressObserver(GetProgressObserver());
    return copy;
  }

private:
  URAFTSettings m_Settings;
  std::shared_ptr<FlowEstimator> m_Estimator;
};

} // namespace

std::unique_ptr<RegistrationMethod>
CreateURAFTMethod(const RegistrationMethodSettings & settings)
{
  settings.uraft.Resolve(); // refuses values out of range before the network loads
  return std::make_unique<URAFTMethod>(settings.uraft, settings.flowEstimator ? settings.flowEstimator
                                                                              : LoadFlowEstimator(settings.uraft));
}

} // namespace uraft

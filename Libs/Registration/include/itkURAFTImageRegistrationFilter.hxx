#ifndef itkURAFTImageRegistrationFilter_hxx
#define itkURAFTImageRegistrationFilter_hxx

#include "itkURAFTImageRegistrationFilter.h"

#include "itkCastImageFilter.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"

#include "uraftImageIO.h"
#include "uraftTensorImageBridge.h"

namespace itk
{

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::URAFTImageRegistrationFilter()
{
  this->SetNumberOfRequiredInputs(2);
  this->RemoveRequiredInputName("Primary");
  this->AddRequiredInputName("FixedImage", 0);
  this->AddRequiredInputName("MovingImage", 1);
  this->AddOptionalInputName("InitialDisplacementField", 2);
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetFixedImage(const FixedImageType * image)
{
  this->SetInput("FixedImage", const_cast<FixedImageType *>(image));
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
auto
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::GetFixedImage() const
  -> const FixedImageType *
{
  return static_cast<const FixedImageType *>(this->ProcessObject::GetInput("FixedImage"));
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetMovingImage(const MovingImageType * image)
{
  this->SetInput("MovingImage", const_cast<MovingImageType *>(image));
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
auto
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::GetMovingImage() const
  -> const MovingImageType *
{
  return static_cast<const MovingImageType *>(this->ProcessObject::GetInput("MovingImage"));
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetInitialDisplacementField(
  const DisplacementFieldType * field)
{
  this->SetInput("InitialDisplacementField", const_cast<DisplacementFieldType *>(field));
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
auto
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::GetInitialDisplacementField() const
  -> const DisplacementFieldType *
{
  return static_cast<const DisplacementFieldType *>(this->ProcessObject::GetInput("InitialDisplacementField"));
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetModelFileName(const std::string & fileName)
{
  if (fileName != m_ModelFileName)
  {
    m_ModelFileName = fileName;
    m_FlowEstimator.reset();
    this->Modified();
  }
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetFlowEstimator(FlowEstimatorPointer estimator)
{
  if (estimator != m_FlowEstimator)
  {
    m_FlowEstimator = std::move(estimator);
    this->Modified();
  }
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
auto
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::GetFlowEstimator() -> FlowEstimatorPointer
{
  if (!m_FlowEstimator)
  {
    try
    {
      const auto path = m_ModelFileName.empty() ? uraft::DefaultModelPath() : std::filesystem::path(m_ModelFileName);
      m_FlowEstimator = std::make_shared<uraft::FlowEstimator>(uraft::LoadModel(path), uraft::ParseDevice(m_Device));
    }
    catch (const std::runtime_error & error)
    {
      itkExceptionMacro(<< error.what());
    }
  }
  return m_FlowEstimator;
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::GenerateOutputInformation()
{
  // The field lives on the fixed image's grid, whatever the moving image's.
  const FixedImageType * fixed = this->GetFixedImage();
  DisplacementFieldType * output = this->GetOutput();
  if (fixed && output)
  {
    output->CopyInformation(fixed);
  }
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::GenerateInputRequestedRegion()
{
  // The network sees whole images.
  for (auto & name : this->GetInputNames())
  {
    if (auto * input = dynamic_cast<ImageBase<ImageDimension> *>(this->ProcessObject::GetInput(name)))
    {
      input->SetRequestedRegionToLargestPossibleRegion();
    }
  }
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::GenerateData()
{
  this->UpdateProgress(0.0f);
  // The network works on float images and float vectors; other pixel types are cast.
  auto castTo = [](auto * target, const auto * image) {
    using InputType = std::remove_cv_t<std::remove_pointer_t<decltype(image)>>;
    using OutputType = std::remove_pointer_t<decltype(target)>;
    auto cast = CastImageFilter<InputType, OutputType>::New();
    cast->SetInput(image);
    cast->Update();
    typename OutputType::Pointer result = cast->GetOutput();
    result->DisconnectPipeline();
    return result;
  };
  auto toFloat = [&](const auto * image) { return castTo(static_cast<uraft::ImageType *>(nullptr), image); };
  const auto fixed = toFloat(this->GetFixedImage());
  const auto moving = uraft::ResampleOntoGrid(toFloat(this->GetMovingImage()), fixed);

  auto estimator = this->GetFlowEstimator();
  estimator->SetIterations(static_cast<int>(m_NumberOfIterations));
  estimator->SetConvergenceTolerance(m_ConvergenceTolerance);
  estimator->SetZeroMotionCalibration(m_ZeroMotionCalibration);
  estimator->SetPrecision(m_Precision);
  estimator->SetMemoryBudget(m_MemoryBudget);
  if (m_NumberOfThreads > 0 || at::get_num_threads() == 1)
  {
    uraft::SetNumberOfThreads(m_NumberOfThreads);
  }

  torch::Tensor initialFlow;
  if (const auto * initial = this->GetInitialDisplacementField())
  {
    const auto field = castTo(static_cast<uraft::DisplacementFieldType *>(nullptr), initial);
    if (!uraft::SameGrid(field, fixed))
    {
      itkExceptionMacro(<< "the initial displacement field must lie on the fixed image's grid");
    }
    initialFlow = uraft::DisplacementFieldToFlow(field);
  }

  torch::Tensor flow;
  try
  {
    estimator->SetNetworkScale(uraft::EffectiveNetworkScale(m_NetworkScale, m_FieldRefinementParameters));
    estimator->SetResidualPasses(uraft::EffectiveResidualPasses(m_ResidualPasses, m_FieldRefinementParameters));
    flow = estimator->Estimate(uraft::ImageToTensor(fixed), uraft::ImageToTensor(moving), initialFlow);
  }
  catch (const std::exception & error)
  {
    itkExceptionMacro(<< "U-RAFT registration failed: " << error.what());
  }
  m_IterationsRun = static_cast<unsigned int>(estimator->LastIterations());
  this->UpdateProgress(0.8f);

  if (m_FieldRefinementParameters.method != uraft::FieldRefinement::None)
  {
    try
    {
      flow = uraft::RefineFlow(fixed, moving, flow, m_FieldRefinementParameters);
    }
    catch (const std::exception & error)
    {
      itkExceptionMacro(<< "refinement of the network's field failed: " << error.what());
    }
  }
  this->UpdateProgress(0.95f);

  auto field = uraft::FlowToDisplacementField(flow, fixed);
  DisplacementFieldType * output = this->GetOutput();
  output->SetBufferedRegion(output->GetRequestedRegion());
  output->Allocate();
  ImageAlgorithm::Copy(field.GetPointer(), output, field->GetLargestPossibleRegion(), output->GetRequestedRegion());
  this->UpdateProgress(1.0f);
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::PrintSelf(std::ostream & os,
                                                                                      Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfIterations: " << m_NumberOfIterations << std::endl;
  os << indent << "ConvergenceTolerance: " << m_ConvergenceTolerance << std::endl;
  os << indent << "ZeroMotionCalibration: " << (m_ZeroMotionCalibration ? "On" : "Off") << std::endl;
  os << indent << "Precision: " << uraft::ToString(m_Precision) << std::endl;
  os << indent << "FieldRefinement: " << uraft::Describe(m_FieldRefinementParameters) << std::endl;
  os << indent << "NetworkScale: ";
  if (m_NetworkScale != 0.0)
  {
    os << m_NetworkScale << std::endl;
  }
  else
  {
    os << "automatic (" << uraft::DefaultNetworkScale(m_FieldRefinementParameters) << ")" << std::endl;
  }
  os << indent << "ResidualPasses: ";
  if (m_ResidualPasses != uraft::AutomaticResidualPasses)
  {
    os << m_ResidualPasses << std::endl;
  }
  else
  {
    os << "automatic (" << uraft::DefaultResidualPasses(m_FieldRefinementParameters) << ")" << std::endl;
  }
  os << indent << "NumberOfThreads: " << m_NumberOfThreads << std::endl;
  os << indent << "Device: " << m_Device << std::endl;
  os << indent << "MemoryBudget: " << m_MemoryBudget << std::endl;
  os << indent << "ModelFileName: " << (m_ModelFileName.empty() ? "(shipped model)" : m_ModelFileName) << std::endl;
  os << indent << "FlowEstimator: " << (m_FlowEstimator ? "loaded" : "not loaded") << std::endl;
}

} // namespace itk

#endif

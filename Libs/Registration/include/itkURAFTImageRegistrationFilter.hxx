#ifndef itkURAFTImageRegistrationFilter_hxx
#define itkURAFTImageRegistrationFilter_hxx

#include "itkURAFTImageRegistrationFilter.h"

#include "itkCastImageFilter.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"

#include "uraftImageIO.h"
#include "uraftTensorImageBridge.h"

#include <algorithm>
#include <sstream>

namespace itk
{

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::URAFTImageRegistrationFilter()
  : m_FieldRefiner(uraft::CreateFieldRefiner(m_Settings.fieldRefinement))
{
  this->SetNumberOfRequiredInputs(2);
  this->RemoveRequiredInputName("Primary");
  this->AddRequiredInputName("FixedImage", 0);
  this->AddRequiredInputName("MovingImage", 1);
  this->AddOptionalInputName("InitialDisplacementField", 2);
  this->SetNumberOfRequiredOutputs(2);
  this->SetNthOutput(1, this->MakeOutput(1));
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
ProcessObject::DataObjectPointer
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::MakeOutput(
  ProcessObject::DataObjectPointerArraySizeType index)
{
  if (index == 1)
  {
    return ConfidenceImageType::New().GetPointer();
  }
  return Superclass::MakeOutput(index);
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
auto
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::GetConfidenceOutput()
  -> ConfidenceImageType *
{
  return static_cast<ConfidenceImageType *>(this->ProcessObject::GetOutput(1));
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
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetSettings(
  const uraft::URAFTSettings & settings)
{
  if (!m_FlowEstimatorGiven &&
      (settings.modelFileName != m_Settings.modelFileName || settings.device != m_Settings.device))
  {
    m_FlowEstimator.reset(); // loaded again from the new file, onto the new device
  }
  m_Settings = settings;
  m_FieldRefiner = uraft::CreateFieldRefiner(settings.fieldRefinement);
  this->Modified();
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetFieldRefiner(
  std::shared_ptr<const uraft::FieldRefiner> refiner)
{
  if (refiner != m_FieldRefiner)
  {
    m_FieldRefiner = std::move(refiner);
    this->Modified();
  }
}

template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
void
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetFlowEstimator(FlowEstimatorPointer estimator)
{
  m_FlowEstimatorGiven = estimator != nullptr;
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
      m_FlowEstimator = uraft::LoadFlowEstimator(m_Settings);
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
URAFTImageRegistrationFilter<TFixedImage, TMovingImage, TDisplacementField>::SetConfidenceEstimator(
  const uraft::ConfidenceEstimator & estimator)
{
  m_ConfidenceEstimator = estimator;
  this->Modified();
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
    this->GetConfidenceOutput()->CopyInformation(fixed);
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
  if (m_Settings.threads > 0 || at::get_num_threads() == 1)
  {
    uraft::SetNumberOfThreads(m_Settings.threads);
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

  const auto size = fixed->GetLargestPossibleRegion().GetSize();
  const long shorterSide = static_cast<long>(std::min(size[0], size[1]));
  bool refined = false;
  torch::Tensor flow;
  try
  {
    // An automatic refinement may give way to the model's fine update; a refiner set as an object always runs.
    refined = m_FieldRefiner &&
              (!m_FieldRefiner->GivesWayToFineUpdate() || m_Settings.Refines(*estimator, shorterSide));
    m_Settings.ApplyTo(*estimator, initialFlow.defined(), refined, shorterSide);
    flow = estimator->Estimate(uraft::ImageToTensor(fixed), uraft::ImageToTensor(moving), initialFlow);
  }
  catch (const std::exception & error)
  {
    itkExceptionMacro(<< "U-RAFT registration failed: " << error.what());
  }
  m_IterationsRun = static_cast<unsigned int>(estimator->LastIterations());
  this->UpdateProgress(0.8f);

  if (refined)
  {
    try
    {
      flow = m_FieldRefiner->Refine(fixed, moving, flow);
    }
    catch (const std::exception & error)
    {
      itkExceptionMacro(<< "refinement of the network's field failed: " << error.what());
    }
  }
  this->UpdateProgress(m_ComputeConfidence ? 0.5f : 0.95f);

  ConfidenceImageType * confidenceOutput = this->GetConfidenceOutput();
  if (m_ComputeConfidence)
  {
    // The swapped pair, from zero, through the same network and refinement.
    torch::Tensor backward;
    try
    {
      m_Settings.ApplyTo(*estimator, false, refined, shorterSide);
      backward = estimator->Estimate(uraft::ImageToTensor(moving), uraft::ImageToTensor(fixed));
      if (refined)
      {
        backward = m_FieldRefiner->Refine(moving, fixed, backward);
      }
    }
    catch (const std::exception & error)
    {
      itkExceptionMacro(<< "the backward registration for the confidence failed: " << error.what());
    }
    if (!m_ConfidenceEstimator)
    {
      try
      {
        m_ConfidenceEstimator = uraft::ConfidenceEstimator::Learned();
      }
      catch (const std::exception & error)
      {
        itkExceptionMacro(<< error.what());
      }
    }
    const auto confidence = m_ConfidenceEstimator->Estimate(fixed, moving, flow, backward);
    confidenceOutput->SetBufferedRegion(confidenceOutput->GetRequestedRegion());
    confidenceOutput->Allocate();
    ImageAlgorithm::Copy(confidence.GetPointer(), confidenceOutput, confidence->GetLargestPossibleRegion(),
                         confidenceOutput->GetRequestedRegion());
  }
  else
  {
    confidenceOutput->SetBufferedRegion(typename ConfidenceImageType::RegionType());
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
  os << indent << "Settings:" << std::endl;
  std::ostringstream settingsIndent;
  settingsIndent << indent.GetNextIndent();
  m_Settings.Print(os, settingsIndent.str());
  os << indent << "FieldRefiner: " << (m_FieldRefiner ? m_FieldRefiner->Describe() : "none") << std::endl;
  os << indent << "FlowEstimator: " << (m_FlowEstimator ? "loaded" : "not loaded") << std::endl;
  os << indent << "ComputeConfidence: " << (m_ComputeConfidence ? "On" : "Off") << std::endl;
  os << indent << "ConfidenceEstimator: "
     << (!m_ConfidenceEstimator ? "the shipped learned one"
                                : m_ConfidenceEstimator->IsLearned() ? "learned" : "forward-backward agreement times texture")
     << std::endl;
}

} // namespace itk

#endif

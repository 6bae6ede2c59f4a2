#ifndef itkURAFTImageRegistrationFilter_h
#define itkURAFTImageRegistrationFilter_h

#include "itkImageToImageFilter.h"
#include "itkVector.h"

#include "uraftFieldRefiner.h"
#include "uraftConfidenceEstimator.h"
#include "uraftFlowEstimator.h"
#include "uraftURAFTSettings.h"

#include <memory>
#include <optional>
#include <string>

namespace itk
{

/** \class URAFTImageRegistrationFilter
 * \brief Deformable registration of 2-D images by an unsupervised RAFT network (U-RAFT).
 *
 * Estimates the displacement field u on the fixed image's grid, in physical units, such that
 * fixed(x) ~ moving(x + u(x)): the output feeds itk::WarpImageFilter (with the fixed image as output
 * geometry) directly, as the output of itk::PDEDeformableRegistrationFilter does.
 *
 * Spacing, origin and direction are honoured: a moving image on another grid is first resampled onto the fixed
 * grid (linear, zero outside). Any image of at least 16 x 16 pixels is accepted. An initial displacement field
 * (for example the previous frame's in a sequence) warm-starts the network's refinement. The network's field, which it
 * estimates at 1/8 resolution, is then refined at full resolution: by default by the model's fine update, or by
 * dense inverse search started from it where the model has none or the images are small
 * (uraft::URAFTSettings::Refines); or by a uraft::FieldRefiner set as an object (SetFieldRefiner). With either, the
 * network by default sees the images at half resolution, which the refinement makes up for. Every setting is one
 * uraft::URAFTSettings value (SetSettings).
 *
 * The network is given either as a model file (the settings' modelFileName; by default the model shipped with the
 * project) or as a shared uraft::FlowEstimator (SetFlowEstimator), which lets many filters of a sequence share one loaded
 * model and the fixed image's encoding. Progress events are invoked before and after the network runs.
 *
 * With ComputeConfidenceOn, a second output (GetConfidenceOutput) gives a per-pixel confidence in [0, 1] of the
 * field on the fixed grid, from the field, a registration of the swapped pair and the images, by a
 * uraft::ConfidenceEstimator (SetConfidenceEstimator; by default the shipped learned one), as
 * uraft::RegistrationConfidence gives it for any method. It doubles the work.
 *
 * \ingroup URAFT
 */
template <typename TFixedImage, typename TMovingImage, typename TDisplacementField>
class ITK_TEMPLATE_EXPORT URAFTImageRegistrationFilter : public ImageToImageFilter<TFixedImage, TDisplacementField>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(URAFTImageRegistrationFilter);

  using Self = URAFTImageRegistrationFilter;
  using Superclass = ImageToImageFilter<TFixedImage, TDisplacementField>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(URAFTImageRegistrationFilter, ImageToImageFilter);

  static constexpr unsigned int ImageDimension = TFixedImage::ImageDimension;
  static_assert(ImageDimension == 2, "U-RAFT registers 2-D images");

  using FixedImageType = TFixedImage;
  using MovingImageType = TMovingImage;
  using DisplacementFieldType = TDisplacementField;
  using DisplacementFieldPointer = typename DisplacementFieldType::Pointer;
  using FlowEstimatorPointer = std::shared_ptr<uraft::FlowEstimator>;
  using ConfidenceImageType = Image<float, ImageDimension>;

  void SetFixedImage(const FixedImageType * image);
  const FixedImageType * GetFixedImage() const;
  void SetMovingImage(const MovingImageType * image);
  const MovingImageType * GetMovingImage() const;
  /** Optional warm start, on the fixed grid in physical units. */
  void SetInitialDisplacementField(const DisplacementFieldType * field);
  const DisplacementFieldType * GetInitialDisplacementField() const;

  /** The estimated field (the filter's output). */
  DisplacementFieldType * GetDisplacementField() { return this->GetOutput(); }

  /** Whether the second output, the field's confidence, is computed (off by default: it doubles the work). */
  itkSetMacro(ComputeConfidence, bool);
  itkGetConstMacro(ComputeConfidence, bool);
  itkBooleanMacro(ComputeConfidence);
  /** The field's confidence in [0, 1] on the fixed grid; empty unless ComputeConfidence is on. */
  ConfidenceImageType * GetConfidenceOutput();
  /** How the confidence is estimated; unset: the shipped learned confidence, loaded when first needed. */
  void SetConfidenceEstimator(const uraft::ConfidenceEstimator & estimator);

  /** Every setting of the registration, as one value (uraft::URAFTSettings): the model file, device, threads,
   *  iterations, precision, the network's scale and residual passes, and the refinement of its field, which this
   *  also sets (SetFieldRefiner). A registration with an initial field runs settings.IterationsFor(true). */
  void SetSettings(const uraft::URAFTSettings & settings);
  const uraft::URAFTSettings & GetSettings() const { return m_Settings; }

  /** The full-resolution refinement of the network's field, as an object; null: the network's own field. The
   *  settings' automatic network scale and residual passes follow whether one runs. A refiner that gives way to the
   *  fine update (the settings' automatic one) runs only where the settings' Refines says so. */
  void SetFieldRefiner(std::shared_ptr<const uraft::FieldRefiner> refiner);
  const std::shared_ptr<const uraft::FieldRefiner> & GetFieldRefiner() const { return m_FieldRefiner; }

  /** A loaded network to use instead of the settings' model file (shared between filters). */
  void SetFlowEstimator(FlowEstimatorPointer estimator);
  /** The network in use; loads the settings' model file on first call. */
  FlowEstimatorPointer GetFlowEstimator();

  /** Iterations the network ran in the last update. */
  itkGetConstMacro(IterationsRun, unsigned int);

protected:
  URAFTImageRegistrationFilter();
  ~URAFTImageRegistrationFilter() override = default;

  /** The moving image may lie on any grid: it is resampled onto the fixed one. */
  void VerifyInputInformation() ITKv5_CONST override {}
  void GenerateOutputInformation() override;
  void GenerateInputRequestedRegion() override;
  void GenerateData() override;
  void PrintSelf(std::ostream & os, Indent indent) const override;
  using Superclass::MakeOutput;
  ProcessObject::DataObjectPointer MakeOutput(ProcessObject::DataObjectPointerArraySizeType index) override;

private:
  uraft::URAFTSettings m_Settings;
  std::shared_ptr<const uraft::FieldRefiner> m_FieldRefiner;
  FlowEstimatorPointer m_FlowEstimator;
  bool m_FlowEstimatorGiven{ false }; ///< set by SetFlowEstimator, not loaded from the settings' model file
  unsigned int m_IterationsRun{ 0 };
  bool m_ComputeConfidence{ false };
  std::optional<uraft::ConfidenceEstimator> m_ConfidenceEstimator;
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkURAFTImageRegistrationFilter.hxx"
#endif

#endif

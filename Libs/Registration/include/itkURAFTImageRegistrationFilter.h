#ifndef itkURAFTImageRegistrationFilter_h
#define itkURAFTImageRegistrationFilter_h

#include "itkImageToImageFilter.h"
#include "itkVector.h"

#include "uraftFlowEstimator.h"
#include "uraftFieldRefinement.h"

#include <memory>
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
 * estimates at 1/8 resolution, is then refined at full resolution (SetFieldRefinement): by default by dense inverse
 * search started from it (uraft::FieldRefinement). With a refinement the network by default sees the images at half
 * resolution (SetNetworkScale), which the refinement makes up for.
 *
 * The network is given either as a model file (SetModelFileName; by default the model shipped with the project)
 * or as a shared uraft::FlowEstimator (SetFlowEstimator), which lets many filters of a sequence share one loaded
 * model and the fixed image's encoding. Progress events are invoked before and after the network runs.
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

  void SetFixedImage(const FixedImageType * image);
  const FixedImageType * GetFixedImage() const;
  void SetMovingImage(const MovingImageType * image);
  const MovingImageType * GetMovingImage() const;
  /** Optional warm start, on the fixed grid in physical units. */
  void SetInitialDisplacementField(const DisplacementFieldType * field);
  const DisplacementFieldType * GetInitialDisplacementField() const;

  /** The estimated field (the filter's output). */
  DisplacementFieldType * GetDisplacementField() { return this->GetOutput(); }

  /** Refinement iterations of the network's update operator; 0 uses the model's default. */
  itkSetMacro(NumberOfIterations, unsigned int);
  itkGetConstMacro(NumberOfIterations, unsigned int);
  /** Stop refining once the mean update is below this many pixels; 0 always runs every iteration. */
  itkSetMacro(ConvergenceTolerance, double);
  itkGetConstMacro(ConvergenceTolerance, double);
  /** Subtract the network's estimate for the fixed image registered to itself (on by default; see
   *  uraft::FlowEstimator::SetZeroMotionCalibration). Computed once per fixed image and iteration count. */
  itkSetMacro(ZeroMotionCalibration, bool);
  itkGetConstMacro(ZeroMotionCalibration, bool);
  itkBooleanMacro(ZeroMotionCalibration);
  /** Arithmetic of the network (uraft::InferencePrecision): Auto (the default) computes in bfloat16 on a CPU with
   *  native bfloat16 and in float32 elsewhere. */
  itkSetEnumMacro(Precision, uraft::InferencePrecision);
  itkGetEnumMacro(Precision, uraft::InferencePrecision);
  /** How the network's field is refined at full resolution: DenseInverseSearch (the default), Variational or
   *  None (the network's own field). */
  void SetFieldRefinement(uraft::FieldRefinement refinement)
  {
    if (m_FieldRefinementParameters.method != refinement)
    {
      m_FieldRefinementParameters.method = refinement;
      this->Modified();
    }
  }
  uraft::FieldRefinement GetFieldRefinement() const { return m_FieldRefinementParameters.method; }
  /** The refinement and the settings of each kind (uraft::FieldRefinementParameters' defaults unless set). */
  void SetFieldRefinementParameters(const uraft::FieldRefinementParameters & parameters)
  {
    m_FieldRefinementParameters = parameters;
    this->Modified();
  }
  const uraft::FieldRefinementParameters & GetFieldRefinementParameters() const { return m_FieldRefinementParameters; }
  /** The fraction of the fixed image's resolution at which the network runs (uraft::FlowEstimator::SetNetworkScale,
   *  in (0, 4]); its field is interpolated back before the refinement. 0 (the default) chooses
   *  uraft::DefaultNetworkScale for the refinement set: one half with a refinement, full resolution without. */
  itkSetMacro(NetworkScale, double);
  itkGetConstMacro(NetworkScale, double);
  /** Residual passes of the network on what its field leaves (uraft::FlowEstimator::SetResidualPasses); -1 (the
   *  default) chooses uraft::DefaultResidualPasses for the refinement set: two without a refinement, none with. */
  itkSetMacro(ResidualPasses, int);
  itkGetConstMacro(ResidualPasses, int);
  /** LibTorch intra-op threads; 0 uses every hardware thread. */
  itkSetMacro(NumberOfThreads, int);
  itkGetConstMacro(NumberOfThreads, int);
  /** "cpu" or "cuda"; a CUDA request on a build without CUDA fails with a clear exception. */
  itkSetStringMacro(Device);
  itkGetStringMacro(Device);
  /** Bytes the correlation volume may take; larger work is refused with a clear exception. */
  itkSetMacro(MemoryBudget, double);
  itkGetConstMacro(MemoryBudget, double);

  /** Model file to load; empty (the default) loads the project's shipped model. */
  void SetModelFileName(const std::string & fileName);
  itkGetStringMacro(ModelFileName);
  /** A loaded network to use instead of a model file (shared between filters). */
  void SetFlowEstimator(FlowEstimatorPointer estimator);
  /** The network in use; loads the model file on first call. */
  FlowEstimatorPointer GetFlowEstimator();

  /** Iterations the network ran in the last update (fewer than requested after a convergence stop). */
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

private:
  unsigned int m_NumberOfIterations{ 0 };
  double m_ConvergenceTolerance{ 0.0 };
  bool m_ZeroMotionCalibration{ true };
  uraft::InferencePrecision m_Precision{ uraft::InferencePrecision::Auto };
  uraft::FieldRefinementParameters m_FieldRefinementParameters;
  double m_NetworkScale{ 0.0 };
  int m_ResidualPasses{ uraft::AutomaticResidualPasses };
  int m_NumberOfThreads{ 0 };
  std::string m_Device{ "cpu" };
  double m_MemoryBudget{ 4.0e9 };
  std::string m_ModelFileName;
  FlowEstimatorPointer m_FlowEstimator;
  unsigned int m_IterationsRun{ 0 };
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkURAFTImageRegistrationFilter.hxx"
#endif

#endif

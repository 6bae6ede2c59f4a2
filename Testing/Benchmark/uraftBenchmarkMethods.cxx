#include "uraftBenchmarkMethods.h"

#include "uraftDemonsRegistration.h"
#include "uraftFlowEstimator.h"
#include "uraftImageIO.h"
#include "uraftModelFile.h"
#include "uraftTensorImageBridge.h"
#include "uraftFieldRefiner.h"

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace uraft::benchmark
{
namespace
{

// ---- OpenCV images and flows

/** The image as 8-bit gray (values clamped to 0..255, as both simulated and recorded frames are). */
cv::Mat
ToGray8(const ImageType * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  cv::Mat pixels(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_32FC1,
                 const_cast<float *>(image->GetBufferPointer()));
  cv::Mat gray;
  pixels.convertTo(gray, CV_8UC1); // saturates and rounds
  return gray;
}

/** OpenCV flow (pixels, x then y: fixed(x) ~ moving(x + p)) as a physical field u = D S p on `grid`. */
DisplacementFieldType::Pointer
FlowToField(const cv::Mat & flow, const ImageType * grid)
{
  auto field = DisplacementFieldType::New();
  field->CopyInformation(grid);
  field->SetRegions(grid->GetLargestPossibleRegion());
  field->Allocate();
  const auto direction = grid->GetDirection();
  const auto spacing = grid->GetSpacing();
  VectorType * out = field->GetBufferPointer();
  for (int y = 0; y < flow.rows; ++y)
  {
    const auto * row = flow.ptr<cv::Vec2f>(y);
    for (int x = 0; x < flow.cols; ++x)
    {
      const double px = row[x][0] * spacing[0];
      const double py = row[x][1] * spacing[1];
      VectorType & u = out[static_cast<size_t>(y) * flow.cols + x];
      u[0] = static_cast<float>(direction[0][0] * px + direction[0][1] * py);
      u[1] = static_cast<float>(direction[1][0] * px + direction[1][1] * py);
    }
  }
  return field;
}

/** Inverse of FlowToField: p = S^-1 D^T u. */
cv::Mat
FieldToFlow(const DisplacementFieldType * field)
{
  const auto size = field->GetLargestPossibleRegion().GetSize();
  cv::Mat flow(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_32FC2);
  const auto direction = field->GetDirection();
  const auto spacing = field->GetSpacing();
  const VectorType * in = field->GetBufferPointer();
  for (int y = 0; y < flow.rows; ++y)
  {
    auto * row = flow.ptr<cv::Vec2f>(y);
    for (int x = 0; x < flow.cols; ++x)
    {
      const VectorType & u = in[static_cast<size_t>(y) * flow.cols + x];
      row[x][0] = static_cast<float>((direction[0][0] * u[0] + direction[1][0] * u[1]) / spacing[0]);
      row[x][1] = static_cast<float>((direction[0][1] * u[0] + direction[1][1] * u[1]) / spacing[1]);
    }
  }
  return flow;
}

// ---- Methods

class URAFTMethod : public Method
{
public:
  URAFTMethod(const std::filesystem::path & model, RAFTVariant variant, const MethodSettings & settings)
    : m_Estimator(LoadModel(model), ParseDevice(settings.uraft.device))
    , m_Settings(settings.uraft)
    , m_Refiner(CreateFieldRefiner(settings.uraft.fieldRefinement))
  {
    if (m_Estimator.GetModel().metadata.variant != variant)
    {
      throw std::runtime_error(model.string() + " holds a " + ToString(m_Estimator.GetModel().metadata.variant) +
                               " network, not a " + ToString(variant) + " one");
    }
    SetNumberOfThreads(m_Settings.threads);
  }

  DisplacementFieldType::Pointer Register(const RegistrationPair & pair, const DisplacementFieldType * initial) override
  {
    // A sequence's pairs share one fixed image: FlowEstimator::Estimate encodes it once.
    const torch::Tensor start = initial ? DisplacementFieldToFlow(initial) : torch::Tensor();
    const auto size = pair.fixed->GetLargestPossibleRegion().GetSize();
    m_Settings.Resolve(m_Refiner != nullptr, static_cast<long>(std::min(size[0], size[1])))
      .ApplyTo(m_Estimator, initial != nullptr);
    auto flow = m_Estimator.Estimate(ImageToTensor(pair.fixed), ImageToTensor(pair.moving), start);
    if (m_Refiner)
    {
      flow = m_Refiner->Refine(pair.fixed, pair.moving, flow); // as the filter (one grid here)
    }
    return FlowToDisplacementField(flow, pair.fixed);
  }

  bool WarmStarts() const override { return true; }

private:
  FlowEstimator m_Estimator;
  URAFTSettings m_Settings;
  std::shared_ptr<const FieldRefiner> m_Refiner;
};

class DemonsMethod : public Method
{
public:
  explicit DemonsMethod(DemonsVariant variant) { m_Parameters.variant = variant; }

  DisplacementFieldType::Pointer Register(const RegistrationPair & pair, const DisplacementFieldType * initial) override
  {
    auto parameters = m_Parameters;
    parameters.initialField = initial;
    return RegisterWithDemons(pair.fixed, pair.moving, parameters);
  }

  bool WarmStarts() const override { return true; }

private:
  DemonsParameters m_Parameters;
};

/** cv::DISOpticalFlow, preset medium; calc(fixed, moving) gives fixed(x) ~ moving(x + flow(x)). */
class DISMethod : public Method
{
public:
  DISMethod()
    : m_Flow(cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM))
  {}

  DisplacementFieldType::Pointer Register(const RegistrationPair & pair, const DisplacementFieldType * initial) override
  {
    // DIS refines a flow of the right size and type that it is given.
    cv::Mat flow = initial ? FieldToFlow(initial) : cv::Mat();
    m_Flow->calc(ToGray8(pair.fixed), ToGray8(pair.moving), flow);
    return FlowToField(flow, pair.fixed);
  }

  bool WarmStarts() const override { return true; }

private:
  cv::Ptr<cv::DISOpticalFlow> m_Flow;
};

/** cv::calcOpticalFlowFarneback with a Gaussian window wide enough for speckle. */
class FarnebackMethod : public Method
{
public:
  DisplacementFieldType::Pointer Register(const RegistrationPair & pair, const DisplacementFieldType * initial) override
  {
    cv::Mat flow = initial ? FieldToFlow(initial) : cv::Mat();
    const int flags = cv::OPTFLOW_FARNEBACK_GAUSSIAN | (initial ? cv::OPTFLOW_USE_INITIAL_FLOW : 0);
    cv::calcOpticalFlowFarneback(ToGray8(pair.fixed), ToGray8(pair.moving), flow,
                                 /*pyr_scale=*/0.5, /*levels=*/4, /*winsize=*/21, /*iterations=*/5,
                                 /*poly_n=*/7, /*poly_sigma=*/1.5, flags);
    return FlowToField(flow, pair.fixed);
  }

  bool WarmStarts() const override { return true; }
};

/** elastix B-spline registration through its executables: parameter file and images in a scratch folder, the
 *  field read back from `transformix -def all`. The time includes the processes' start and the file I/O. */
class ElastixMethod : public Method
{
public:
  ElastixMethod(const MethodSettings & settings)
    : m_Elastix(FindExecutable("elastix"))
    , m_Transformix(FindExecutable("transformix"))
    , m_Threads(settings.uraft.threads)
  {
    auto base = settings.scratchDirectory.empty() ? std::filesystem::temp_directory_path() : settings.scratchDirectory;
    m_Folder = base / ("uraft-benchmark-elastix-" + std::to_string(::getpid()));
    std::filesystem::create_directories(m_Folder);
  }

  ~ElastixMethod() override
  {
    std::error_code ignored;
    std::filesystem::remove_all(m_Folder, ignored);
  }

  DisplacementFieldType::Pointer Register(const RegistrationPair & pair, const DisplacementFieldType *) override
  {
    const auto spacing = pair.fixed->GetSpacing()[0];
    const auto parameters = m_Folder / "bspline.txt";
    {
      std::ofstream file(parameters);
      file << "(FixedInternalImagePixelType \"float\")\n(MovingInternalImagePixelType \"float\")\n"
           << "(FixedImageDimension 2)\n(MovingImageDimension 2)\n(UseDirectionCosines \"true\")\n"
           << "(Registration \"MultiResolutionRegistration\")\n(Interpolator \"BSplineInterpolator\")\n"
           << "(ResampleInterpolator \"FinalBSplineInterpolator\")\n(Resampler \"DefaultResampler\")\n"
           << "(FixedImagePyramid \"FixedSmoothingImagePyramid\")\n(MovingImagePyramid \"MovingSmoothingImagePyramid\")\n"
           << "(Optimizer \"AdaptiveStochasticGradientDescent\")\n(Transform \"BSplineTransform\")\n"
           << "(Metric \"AdvancedNormalizedCorrelation\")\n(NumberOfResolutions 3)\n"
           << "(FinalGridSpacingInPhysicalUnits " << 16.0 * spacing << ")\n"
           << "(MaximumNumberOfIterations 250)\n(NumberOfSpatialSamples 4096)\n(NewSamplesEveryIteration \"true\")\n"
           << "(ImageSampler \"RandomCoordinate\")\n(BSplineInterpolationOrder 1)\n(FinalBSplineInterpolationOrder 3)\n"
           << "(DefaultPixelValue 0)\n(WriteResultImage \"false\")\n(ResultImageFormat \"mha\")\n"
           << "(HowToCombineTransforms \"Compose\")\n(AutomaticTransformInitialization \"false\")\n";
    }
    const auto fixed = m_Folder / "fixed.mha";
    const auto moving = m_Folder / "moving.mha";
    WriteImage(pair.fixed, fixed);
    WriteImage(pair.moving, moving);
    const auto output = m_Folder / "out";
    std::filesystem::remove_all(output);
    std::filesystem::create_directories(output);
    const auto log = m_Folder / "log.txt";
    Run("'" + m_Elastix.string() + "' -f '" + fixed.string() + "' -m '" + moving.string() + "' -p '" +
          parameters.string() + "' -out '" + output.string() + "' -threads " + std::to_string(std::max(1, m_Threads)),
        log);
    Run("'" + m_Transformix.string() + "' -def all -tp '" + (output / "TransformParameters.0.txt").string() +
          "' -out '" + output.string() + "'",
        log);
    for (const char * name : { "deformationField.mha", "deformationField.mhd", "deformationField.nii" })
    {
      if (std::filesystem::is_regular_file(output / name))
      {
        // elastix's transform maps fixed points to moving ones: T(x) = x + u(x), the project's convention.
        return ReadDisplacementField(output / name);
      }
    }
    throw std::runtime_error("transformix wrote no deformation field (see " + log.string() + ")");
  }

private:
  static void Run(const std::string & command, const std::filesystem::path & log)
  {
    if (std::system((command + " > '" + log.string() + "' 2>&1").c_str()) != 0)
    {
      std::ifstream file(log);
      std::string line, last;
      while (std::getline(file, line))
      {
        if (!line.empty())
        {
          last = line;
        }
      }
      throw std::runtime_error("'" + command.substr(0, command.find(' ')) + "' failed: " + last);
    }
  }

  std::filesystem::path m_Elastix, m_Transformix, m_Folder;
  int m_Threads;
};

} // namespace

const std::vector<MethodName> &
KnownMethods()
{
  static const std::vector<MethodName> methods{ { "uraftSmall", "U-RAFT small" },
                                                { "uraftFull", "U-RAFT full" },
                                                { "demons", "Demons (Thirion)" },
                                                { "symmetricDemons", "Demons (symmetric forces)" },
                                                { "diffeomorphicDemons", "Demons (diffeomorphic)" },
                                                { "dis", "OpenCV DIS (medium)" },
                                                { "farneback", "OpenCV Farneback" },
                                                { "elastix", "elastix B-spline" } };
  return methods;
}

std::string
MethodLabel(const std::string & key)
{
  for (const auto & method : KnownMethods())
  {
    if (method.key == key)
    {
      return method.label;
    }
  }
  return key;
}

std::filesystem::path
FindExecutable(const std::string & name)
{
  const char * path = std::getenv("PATH");
  std::stringstream folders(path ? path : "");
  std::string folder;
  while (std::getline(folders, folder, ':'))
  {
    const auto candidate = std::filesystem::path(folder.empty() ? "." : folder) / name;
    if (std::filesystem::is_regular_file(candidate) && ::access(candidate.c_str(), X_OK) == 0)
    {
      return candidate;
    }
  }
  return {};
}

std::filesystem::path
SmallModelPath(const MethodSettings & settings)
{
  const std::filesystem::path small = settings.uraft.modelFileName;
  if (!small.empty())
  {
    return std::filesystem::is_regular_file(small) ? small : std::filesystem::path();
  }
  try
  {
    return DefaultModelPath();
  }
  catch (const std::exception &)
  {
    return {};
  }
}

std::string
Unavailability(const std::string & key, const MethodSettings & settings)
{
  if (key == "uraftSmall")
  {
    const std::filesystem::path small = settings.uraft.modelFileName;
    if (!small.empty() && !std::filesystem::is_regular_file(small))
    {
      return "model file " + small.string() + " does not exist";
    }
    return SmallModelPath(settings).empty() ? "no model (the shipped model is missing; give --model)" : "";
  }
  if (key == "uraftFull")
  {
    if (settings.fullModel.empty())
    {
      return "not available (no full model is shipped; give --fullModel)";
    }
    return std::filesystem::is_regular_file(settings.fullModel)
             ? ""
             : "model file " + settings.fullModel.string() + " does not exist";
  }
  if (key == "elastix")
  {
    return FindExecutable("elastix").empty() || FindExecutable("transformix").empty()
             ? "not installed (elastix and transformix are not on PATH)"
             : "";
  }
  for (const auto & method : KnownMethods())
  {
    if (method.key == key)
    {
      return "";
    }
  }
  return "unknown method";
}

std::unique_ptr<Method>
CreateMethod(const std::string & key, const MethodSettings & settings)
{
  if (const auto why = Unavailability(key, settings); !why.empty())
  {
    throw std::runtime_error(key + ": " + why);
  }
  if (key == "uraftSmall" || key == "uraftFull")
  {
    const bool small = key == "uraftSmall";
    return std::make_unique<URAFTMethod>(small ? SmallModelPath(settings) : settings.fullModel,
                                         small ? RAFTVariant::Small : RAFTVariant::Full, settings);
  }
  if (key == "demons" || key == "symmetricDemons" || key == "diffeomorphicDemons")
  {
    return std::make_unique<DemonsMethod>(DemonsVariantFromString(key));
  }
  if (key == "dis")
  {
    return std::make_unique<DISMethod>();
  }
  if (key == "farneback")
  {
    return std::make_unique<FarnebackMethod>();
  }
  return std::make_unique<ElastixMethod>(settings);
}

} // namespace uraft::benchmark

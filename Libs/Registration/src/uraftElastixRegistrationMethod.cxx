#include "uraftRegistrationMethodFactories.h"

#include "uraftImageIO.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace uraft
{
namespace
{

/** The full path of an executable found on PATH; empty when none. */
std::filesystem::path FindExecutable(const std::string & name)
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

/** elastix B-spline registration through its executables: parameter file and images in a scratch folder, the
 *  field read back from `transformix -def all`. Its time includes the processes' start and the file I/O. */
class ElastixMethod : public RegistrationMethod
{
public:
  ElastixMethod(const std::filesystem::path & scratchDirectory, int threads)
    : m_Elastix(FindExecutable("elastix"))
    , m_Transformix(FindExecutable("transformix"))
    , m_ScratchDirectory(scratchDirectory)
    , m_Threads(threads)
  {
    static std::atomic<int> copies{ 0 }; // a folder for each copy in each process
    const auto base = scratchDirectory.empty() ? std::filesystem::temp_directory_path() : scratchDirectory;
    m_Folder = base / ("uraft-elastix-" + std::to_string(::getpid()) + "-" + std::to_string(copies++));
    std::filesystem::create_directories(m_Folder);
  }

  ~ElastixMethod() override
  {
    std::error_code ignored;
    std::filesystem::remove_all(m_Folder, ignored);
  }

  ElastixMethod(const ElastixMethod &) = delete;
  ElastixMethod & operator=(const ElastixMethod &) = delete;

  DisplacementFieldType::Pointer Register(const ImageType * fixed, const ImageType * moving,
                                          const DisplacementFieldType *) override
  {
    const auto parameters = m_Folder / "bspline.txt";
    WriteParameters(parameters, fixed->GetSpacing()[0]);
    const auto fixedFile = m_Folder / "fixed.mha";
    const auto movingFile = m_Folder / "moving.mha";
    WriteImage(fixed, fixedFile);
    WriteImage(moving, movingFile);
    const auto output = m_Folder / "out";
    std::filesystem::remove_all(output);
    std::filesystem::create_directories(output);
    const auto log = m_Folder / "log.txt";
    Run("'" + m_Elastix.string() + "' -f '" + fixedFile.string() + "' -m '" + movingFile.string() + "' -p '" +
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

  bool WarmStarts() const override { return false; }

  std::unique_ptr<RegistrationMethod> Clone(int threads) const override
  {
    return std::make_unique<ElastixMethod>(m_ScratchDirectory, threads);
  }

private:
  /** A 3-level B-spline registration with normalized correlation, its final grid 16 pixels apart. */
  static void WriteParameters(const std::filesystem::path & path, double spacing)
  {
    std::ofstream file(path);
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
    if (!file)
    {
      throw std::runtime_error("cannot write " + path.string());
    }
  }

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

  std::filesystem::path m_Elastix, m_Transformix, m_ScratchDirectory, m_Folder;
  int m_Threads;
};

} // namespace

std::string
ElastixUnavailability()
{
  return FindExecutable("elastix").empty() || FindExecutable("transformix").empty()
           ? "not installed (elastix and transformix are not on PATH)"
           : "";
}

std::unique_ptr<RegistrationMethod>
CreateElastixMethod(const RegistrationMethodSettings & settings)
{
  return std::make_unique<ElastixMethod>(settings.scratchDirectory, settings.uraft.threads);
}

} // namespace uraft

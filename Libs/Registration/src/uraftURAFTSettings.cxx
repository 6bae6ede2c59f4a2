#include "uraftURAFTSettings.h"

#include "uraftFlowEstimator.h"
#include "uraftModelFile.h"

#include <ostream>
#include <sstream>
#include <stdexcept>

namespace uraft
{

URAFTSettings
URAFTSettings::Resolve(bool refined, long shorterSide) const
{
  URAFTSettings resolved = *this;
  if (networkScale == AutomaticNetworkScale)
  {
    const bool halfIsLargeEnough = shorterSide == 0 || shorterSide >= 2 * HalfResolutionMinimumSide;
    resolved.networkScale = refined && halfIsLargeEnough ? 0.5 : 1.0;
  }
  if (residualPasses == AutomaticResidualPasses)
  {
    resolved.residualPasses = refined ? 0 : 2;
  }
  if (!(resolved.networkScale > 0.0 && resolved.networkScale <= FlowEstimator::MaximumScale))
  {
    std::ostringstream message;
    message << "the network scale must lie in (0, " << FlowEstimator::MaximumScale << "], not " << networkScale;
    throw std::invalid_argument(message.str());
  }
  if (resolved.residualPasses < 0)
  {
    throw std::invalid_argument("the number of residual passes cannot be negative (" +
                                std::to_string(residualPasses) + ")");
  }
  if (!(memoryBudget > 0.0))
  {
    throw std::invalid_argument("the memory budget must be positive");
  }
  return resolved;
}

unsigned int
URAFTSettings::IterationsFor(bool warmStarted) const
{
  return warmStarted && iterations == 0 ? warmStartIterations : iterations;
}

bool
URAFTSettings::Refines(const FlowEstimator & estimator, long shorterSide) const
{
  switch (fieldRefinement.method)
  {
    case FieldRefinement::None:
      return false;
    case FieldRefinement::DenseInverseSearch:
      return true;
    case FieldRefinement::Automatic:
      break;
  }
  const bool halfResolution = Resolve(/*refined=*/true, shorterSide).networkScale <= 0.5;
  return !(fineUpdate && estimator.GetModel().fineUpdate && halfResolution);
}

void
URAFTSettings::ApplyTo(FlowEstimator & estimator, bool warmStarted, bool refined, long shorterSide) const
{
  const bool fine = fineUpdate && estimator.GetModel().fineUpdate && !refined;
  const URAFTSettings resolved = Resolve(refined || fine, shorterSide);
  estimator.SetIterations(static_cast<int>(IterationsFor(warmStarted)));
  estimator.SetZeroMotionCalibration(zeroMotionCalibration);
  estimator.SetPrecision(precision);
  estimator.SetMemoryBudget(memoryBudget);
  estimator.SetNetworkScale(resolved.networkScale);
  estimator.SetFineUpdateIterations(fine ? -1 : 0);
  estimator.SetResidualPasses(resolved.residualPasses);
}

void
URAFTSettings::Print(std::ostream & os, const std::string & indent) const
{
  URAFTSettings resolved = *this;
  try
  {
    resolved = Resolve();
  }
  catch (const std::invalid_argument &)
  {
    // Printed as set; the registration refuses them.
  }
  os << indent << "ModelFileName: " << (modelFileName.empty() ? "(shipped model)" : modelFileName) << '\n';
  os << indent << "Device: " << device << '\n';
  os << indent << "Threads: " << threads << (threads == 0 ? " (every hardware thread)" : "") << '\n';
  os << indent << "Iterations: " << iterations << (iterations == 0 ? " (the model's default)" : "") << '\n';
  os << indent << "WarmStartIterations: " << warmStartIterations << '\n';
  os << indent << "ZeroMotionCalibration: " << (zeroMotionCalibration ? "On" : "Off") << '\n';
  os << indent << "FineUpdate: " << (fineUpdate ? "On" : "Off") << '\n';
  os << indent << "Precision: " << ToString(precision) << '\n';
  os << indent << "NetworkScale: " << resolved.networkScale;
  if (networkScale == AutomaticNetworkScale)
  {
    // Resolved without an image: smaller images keep their full resolution.
    os << (resolved.networkScale < 1.0 ? " (automatic; 1 where the shorter side is under " +
                                           std::to_string(2 * HalfResolutionMinimumSide) + " pixels)"
                                       : " (automatic)");
  }
  os << '\n';
  os << indent << "ResidualPasses: " << resolved.residualPasses
     << (residualPasses == AutomaticResidualPasses ? " (automatic)" : "") << '\n';
  os << indent << "FieldRefinement: " << Describe(fieldRefinement) << '\n';
  os << indent << "MemoryBudget: " << memoryBudget << '\n';
}

std::shared_ptr<FlowEstimator>
LoadFlowEstimator(const URAFTSettings & settings)
{
  const auto path =
    settings.modelFileName.empty() ? DefaultModelPath() : std::filesystem::path(settings.modelFileName);
  return std::make_shared<FlowEstimator>(LoadModel(path), ParseDevice(settings.device));
}

} // namespace uraft

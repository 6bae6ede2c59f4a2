#include "uraftURAFTSettingsArguments.h"

namespace uraft::cli
{

URAFTSettings
ReadURAFTSettings(const Arguments & arguments)
{
  URAFTSettings settings;
  try
  {
    if (arguments.HasValue("model"))
    {
      settings.modelFileName = arguments.GetString("model");
    }
    settings.device = arguments.GetString("device");
    settings.threads = arguments.GetInt("threads");
    if (arguments.GetInt("iterations") < 0)
    {
      throw UsageError("--iterations must be 0 or more");
    }
    settings.iterations = static_cast<unsigned int>(arguments.GetInt("iterations"));
    settings.zeroMotionCalibration = !arguments.GetBool("skipZeroMotionCalibration");
    settings.fineUpdate = !arguments.GetBool("skipFineUpdate");
    settings.precision = ParseInferencePrecision(arguments.GetString("precision"));
    settings.networkScale = arguments.GetDouble("networkScale");
    settings.residualPasses = arguments.GetInt("residualPasses");
    settings.fieldRefinement =
      ParseFieldRefinementParameters(arguments.GetString("fieldRefinement"), arguments.GetString("disPreset"));
    settings.Resolve(); // refuses values out of range before any work
  }
  catch (const std::invalid_argument & error)
  {
    throw UsageError(error.what());
  }
  return settings;
}

} // namespace uraft::cli

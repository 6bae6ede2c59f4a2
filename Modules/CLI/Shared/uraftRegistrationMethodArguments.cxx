#include "uraftRegistrationMethodArguments.h"

#include "uraftURAFTSettingsArguments.h"

namespace uraft::cli
{

RegistrationMethodSettings
ReadRegistrationMethodSettings(const Arguments & arguments)
{
  RegistrationMethodSettings settings;
  settings.uraft = ReadURAFTSettings(arguments);
  if (settings.uraft.iterations > 0)
  {
    settings.demons.iterations.assign(settings.demons.iterations.size(), settings.uraft.iterations);
  }
  settings.demons.fieldSmoothingSigma = arguments.GetDouble("fieldSmoothingSigma");
  settings.demons.speckleSmoothingSigma = arguments.GetDouble("speckleSmoothingSigma");
  return settings;
}

} // namespace uraft::cli

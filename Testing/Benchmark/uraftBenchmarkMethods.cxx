#include "uraftBenchmarkMethods.h"

#include "uraftFlowEstimator.h"
#include "uraftModelFile.h"

#include <stdexcept>

namespace uraft::benchmark
{

const std::vector<MethodName> &
KnownMethods()
{
  static const std::vector<MethodName> methods = [] {
    std::vector<MethodName> known{ { "uraftSmall", "U-RAFT small" }, { "uraftFull", "U-RAFT full" } };
    for (const auto & method : RegistrationMethods())
    {
      if (method.key != "uraft")
      {
        known.push_back({ method.key, method.label });
      }
    }
    return known;
  }();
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
SmallModelPath(const MethodSettings & settings)
{
  const std::filesystem::path small = settings.registration.uraft.modelFileName;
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
    const std::filesystem::path small = settings.registration.uraft.modelFileName;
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
  return key == "uraft" ? "unknown method" : RegistrationMethodUnavailability(key, settings.registration);
}

std::unique_ptr<RegistrationMethod>
CreateMethod(const std::string & key, const MethodSettings & settings)
{
  if (const auto why = Unavailability(key, settings); !why.empty())
  {
    throw std::runtime_error(key + ": " + why);
  }
  if (key != "uraftSmall" && key != "uraftFull")
  {
    return CreateRegistrationMethod(key, settings.registration);
  }
  const bool small = key == "uraftSmall";
  RegistrationMethodSettings registration = settings.registration;
  registration.uraft.modelFileName = (small ? SmallModelPath(settings) : settings.fullModel).string();
  registration.flowEstimator = LoadFlowEstimator(registration.uraft);
  const RAFTVariant expected = small ? RAFTVariant::Small : RAFTVariant::Full;
  const RAFTVariant variant = registration.flowEstimator->GetModel().metadata.variant;
  if (variant != expected)
  {
    throw std::runtime_error(registration.uraft.modelFileName + " holds a " + ToString(variant) + " network, not a " +
                             ToString(expected) + " one");
  }
  return CreateRegistrationMethod("uraft", registration);
}

} // namespace uraft::benchmark

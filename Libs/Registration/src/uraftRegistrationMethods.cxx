#include "uraftRegistrationMethods.h"

#include "uraftModelFile.h"
#include "uraftRegistrationMethodFactories.h"

#include <stdexcept>

namespace uraft
{
namespace
{

const RegistrationMethodName * Find(std::string_view key)
{
  for (const auto & method : RegistrationMethods())
  {
    if (method.key == key)
    {
      return &method;
    }
  }
  return nullptr;
}

} // namespace

const std::vector<RegistrationMethodName> &
RegistrationMethods()
{
  static const std::vector<RegistrationMethodName> methods{ { "uraft", "U-RAFT" },
                                                            { "demons", "Demons (Thirion)" },
                                                            { "symmetricDemons", "Demons (symmetric forces)" },
                                                            { "diffeomorphicDemons", "Demons (diffeomorphic)" },
                                                            { "dis", "OpenCV DIS (medium)" },
                                                            { "farneback", "OpenCV Farneback" },
                                                            { "elastix", "elastix B-spline" } };
  return methods;
}

std::string
RegistrationMethodLabel(std::string_view key)
{
  const RegistrationMethodName * method = Find(key);
  return method ? method->label : std::string(key);
}

std::string
RegistrationMethodUnavailability(std::string_view key, const RegistrationMethodSettings & settings)
{
  if (key == "uraft")
  {
    const std::filesystem::path model = settings.uraft.modelFileName;
    if (settings.flowEstimator || (!model.empty() && std::filesystem::is_regular_file(model)))
    {
      return "";
    }
    if (!model.empty())
    {
      return "model file " + model.string() + " does not exist";
    }
    try
    {
      DefaultModelPath();
      return "";
    }
    catch (const std::exception &)
    {
      return "no model (the shipped model is missing; give a model file)";
    }
  }
  if (key == "elastix")
  {
    return ElastixUnavailability();
  }
  return Find(key) ? "" : "unknown method";
}

std::unique_ptr<RegistrationMethod>
CreateRegistrationMethod(std::string_view key, const RegistrationMethodSettings & settings)
{
  const std::string name(key);
  if (!Find(key))
  {
    std::string known;
    for (const auto & method : RegistrationMethods())
    {
      known += (known.empty() ? "" : ", ") + method.key;
    }
    throw std::invalid_argument("unknown registration method \"" + name + "\" (expected " + known + ")");
  }
  if (const std::string why = RegistrationMethodUnavailability(key, settings); !why.empty())
  {
    throw std::runtime_error(name + ": " + why);
  }
  if (key == "uraft")
  {
    return CreateURAFTMethod(settings);
  }
  if (key == "demons" || key == "symmetricDemons" || key == "diffeomorphicDemons")
  {
    DemonsParameters parameters = settings.demons;
    parameters.variant = DemonsVariantFromString(key);
    return CreateDemonsMethod(parameters);
  }
  if (key == "dis")
  {
    return CreateDISMethod();
  }
  if (key == "farneback")
  {
    return CreateFarnebackMethod();
  }
  return CreateElastixMethod(settings);
}

} // namespace uraft

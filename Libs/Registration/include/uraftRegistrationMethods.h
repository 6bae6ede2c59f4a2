#ifndef uraftRegistrationMethods_h
#define uraftRegistrationMethods_h

#include "uraftDemonsRegistration.h"
#include "uraftRegistrationMethod.h"
#include "uraftURAFTSettings.h"

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace uraft
{

class FlowEstimator;

/** The settings of every registration method, as one value; each method reads its own part. */
struct RegistrationMethodSettings
{
  /** uraft: every setting of itk::URAFTImageRegistrationFilter. Its threads are every method's: LibTorch's for
   *  uraft, OpenCV's for dis and farneback, elastix's own; the demons use ITK's global default. */
  URAFTSettings uraft;
  /** uraft: a loaded network to use (shared by every copy); null: loaded from uraft.modelFileName. */
  std::shared_ptr<FlowEstimator> flowEstimator;
  /** demons, symmetricDemons, diffeomorphicDemons: their settings; the variant is the method's. */
  DemonsParameters demons;
  /** elastix: where its files go (a folder of its own is made in it and removed after); empty: the system's
   *  temporary folder. */
  std::filesystem::path scratchDirectory;
};

/** A method of the registry: the name the modules and the API use, and the one reports give it. */
struct RegistrationMethodName
{
  std::string key;
  std::string label;
};

/** Every method of the registry, in report order: uraft, demons, symmetricDemons, diffeomorphicDemons, dis,
 *  farneback, elastix. */
const std::vector<RegistrationMethodName> & RegistrationMethods();

/** The report label of a key (the key itself when unknown). */
std::string RegistrationMethodLabel(std::string_view key);

/** Why a method cannot run here ("" when it can): an unknown name, a missing model file or executable. Loads
 *  nothing. */
std::string RegistrationMethodUnavailability(std::string_view key, const RegistrationMethodSettings & settings);

/** The method of this name, loaded (a uraft method loads its network unless settings.flowEstimator is given).
 *  Throws std::invalid_argument for an unknown name or invalid settings, std::runtime_error when the method is not
 *  available. */
std::unique_ptr<RegistrationMethod> CreateRegistrationMethod(std::string_view key,
                                                             const RegistrationMethodSettings & settings);

} // namespace uraft

#endif

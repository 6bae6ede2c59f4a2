#ifndef uraftBenchmarkMethods_h
#define uraftBenchmarkMethods_h

#include "uraftRegistrationMethods.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace uraft::benchmark
{

/** A method the benchmark compares: its --methods key and the name the report gives it. The registry's methods
 *  (RegistrationMethods), with U-RAFT as two networks, uraftSmall and uraftFull. */
struct MethodName
{
  std::string key;
  std::string label;
};

/** Every method, in report order. */
const std::vector<MethodName> & KnownMethods();
/** The report label of a key (the key itself when unknown). */
std::string MethodLabel(const std::string & key);

struct MethodSettings
{
  /** Of every method, as the modules'; its uraft.modelFileName is uraftSmall's (empty: the shipped model). */
  RegistrationMethodSettings registration;
  std::filesystem::path fullModel; ///< empty: uraftFull is not available
};

/** Why a method cannot run here ("" when it can): a missing model file or executable. Touches neither LibTorch
 *  nor OpenCV, so that child processes forked afterwards start clean. */
std::string Unavailability(const std::string & key, const MethodSettings & settings);

/** The model file uraftSmall uses (settings.registration.uraft.modelFileName or the shipped one); empty when there
 *  is none. */
std::filesystem::path SmallModelPath(const MethodSettings & settings);

/** Creates (and loads the model of) an available method from the registry (CreateRegistrationMethod). Throws
 *  std::runtime_error otherwise, and for a U-RAFT model of the other network. */
std::unique_ptr<RegistrationMethod> CreateMethod(const std::string & key, const MethodSettings & settings);

} // namespace uraft::benchmark

#endif

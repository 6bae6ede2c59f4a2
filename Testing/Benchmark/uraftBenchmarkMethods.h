#ifndef uraftBenchmarkMethods_h
#define uraftBenchmarkMethods_h

#include "uraftBenchmarkData.h"
#include "uraftURAFTSettings.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace uraft::benchmark
{

/** A method the benchmark knows: its command-line key and the name the report gives it. */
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
  /** Of both U-RAFT networks, as the pipeline's; its modelFileName is uraftSmall's (empty: the shipped model), its
   *  threads every method's. */
  URAFTSettings uraft;
  std::filesystem::path fullModel; ///< empty: uraftFull is not available
  std::filesystem::path scratchDirectory; ///< for elastix's files
};

/** Why a method cannot run here ("" when it can): a missing model file or executable. Touches neither LibTorch
 *  nor OpenCV, so that child processes forked afterwards start clean. */
std::string Unavailability(const std::string & key, const MethodSettings & settings);

/** The model file uraftSmall uses (settings.uraft.modelFileName or the shipped one); empty when there is none. */
std::filesystem::path SmallModelPath(const MethodSettings & settings);

/** One registration method. Register returns the field on the fixed grid, in mm, fixed(x) ~ moving(x + u(x)). */
class Method
{
public:
  virtual ~Method() = default;
  /** Called before the pairs of a data set. */
  virtual void Start(const Dataset &) {}
  /** `initial` (may be null) is the previous frame's field, for methods that can start from one. */
  virtual DisplacementFieldType::Pointer Register(const RegistrationPair & pair, const DisplacementFieldType * initial) = 0;
  /** Whether Register uses `initial`. */
  virtual bool WarmStarts() const { return false; }
};

/** Creates (and loads the model of) an available method. Throws std::runtime_error otherwise. */
std::unique_ptr<Method> CreateMethod(const std::string & key, const MethodSettings & settings);

/** The full path of an executable found on PATH; empty when none. */
std::filesystem::path FindExecutable(const std::string & name);

} // namespace uraft::benchmark

#endif

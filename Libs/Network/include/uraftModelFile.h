#ifndef uraftModelFile_h
#define uraftModelFile_h

#include "uraftFineUpdateBlock.h"
#include "uraftImagePreprocessing.h"
#include "uraftRAFT.h"

#include <filesystem>
#include <string>

namespace uraft
{

/** How a model file stores the weights; in memory they are float32 either way. Float16 halves the file (the
 *  full variant's 21 MB become 11) at a relative rounding of 2^-11, below what bfloat16 inference rounds. */
enum class WeightStorage
{
  Float32,
  Float16
};

/** "float32" or "float16"; throws std::invalid_argument otherwise. */
WeightStorage ParseWeightStorage(const std::string & name);
std::string ToString(WeightStorage storage);

/** What a model file records besides the weights. */
struct ModelMetadata
{
  RAFTVariant variant = RAFTVariant::Small;
  int iterations = 12;                  ///< default refinement iterations at inference
  IntensityNormalization normalization; ///< percentiles used in training
  std::string trainingData;             ///< free text: data sets, command line
  int64_t trainingSteps = 0;
  std::string projectVersion;
  std::string created; ///< ISO 8601 time stamp
  WeightStorage weightStorage = WeightStorage::Float32;
  int fineUpdateIterations = 0; ///< iterations of the model's fine update at inference (0 when it has none)
};

struct Model
{
  RAFT network{ nullptr };
  FineUpdateBlock fineUpdate{ nullptr }; ///< null when the model has none
  ModelMetadata metadata;
};

/** Writes weights and metadata (a LibTorch archive with a format tag), atomically, the weights as
 *  `metadata.weightStorage` says (float16 files carry format version 2, files with a fine update version 3, which
 *  older builds refuse). */
void SaveModel(const Model & model, const std::filesystem::path & path);

/** Loads a model file; a missing, truncated, foreign or incompatible file throws std::runtime_error with a
 *  one-line message naming the file. The network is returned in evaluation mode on the CPU. */
Model LoadModel(const std::filesystem::path & path);

/** Copies every parameter and buffer of `source`'s network and fine update into `target`'s, which has the same
 *  architecture. */
void CopyWeights(const Model & source, Model & target);

/** A model with a network of its own: the same configuration, weights and metadata, sharing no tensor. */
Model CloneModel(const Model & model);

/** The same configuration and metadata with freshly initialised weights (LibTorch's generator), a fine update
 *  included where the model has one: the control that a model-quality figure must clearly beat. */
Model UntrainedCopy(const Model & model);

/** File names of the models shipped with the project (Resources/Models, installed in share/URAFT/Models). */
inline constexpr const char * ShippedSmallModelFileName = "uraft-small.pt"; ///< the default model
inline constexpr const char * ShippedFullModelFileName = "uraft-full.pt";

/** The model shipped with the project: $URAFT_MODEL if set, else uraft-small.pt in share/URAFT/Models beside
 *  the running executable's bin folder (the build tree mirrors the install tree). Throws if none exists. */
std::filesystem::path DefaultModelPath();

/** A model shipped with the project, by file name (uraft-small.pt, uraft-full.pt), in share/URAFT/Models beside
 *  the running executable's bin folder; empty when it is not there. */
std::filesystem::path ShippedModelPath(const std::string & fileName);

} // namespace uraft

#endif

#include "uraftModelFile.h"

#include <torch/serialize.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace uraft
{
namespace
{

constexpr const char * FormatKey = "uraft.format";
constexpr const char * FormatName = "U-RAFT model";
constexpr int64_t FormatVersion = 3; // 2: optional float16 weights (uraft.weight_storage); 3: the fine update
constexpr int64_t HalfFormatVersion = 2;    // what float16 files without a fine update carry
constexpr int64_t Float32FormatVersion = 1; // what float32 files without one carry, so older builds read them

void
WriteString(torch::serialize::OutputArchive & archive, const std::string & key, const std::string & value)
{
  archive.write(key, c10::IValue(value));
}

std::string
ReadString(torch::serialize::InputArchive & archive, const std::string & key)
{
  c10::IValue value;
  if (!archive.try_read(key, value) || !value.isString())
  {
    throw std::runtime_error("missing entry " + key);
  }
  return value.toStringRef();
}

double
ReadNumber(torch::serialize::InputArchive & archive, const std::string & key)
{
  c10::IValue value;
  if (!archive.try_read(key, value) || !(value.isDouble() || value.isInt()))
  {
    throw std::runtime_error("missing entry " + key);
  }
  return value.isDouble() ? value.toDouble() : static_cast<double>(value.toInt());
}

std::string
FirstLine(const std::string & text)
{
  return text.substr(0, text.find('\n'));
}

/** Module::save's layout (a nested archive per child module) with floating-point tensors stored as float16. */
void
SaveHalfPrecision(const torch::nn::Module & module, torch::serialize::OutputArchive & archive)
{
  const auto half = [](const torch::Tensor & tensor) {
    return tensor.is_floating_point() ? tensor.detach().to(torch::kHalf) : tensor.detach();
  };
  for (const auto & parameter : module.named_parameters(/*recurse=*/false))
  {
    archive.write(parameter.key(), half(parameter.value()));
  }
  for (const auto & buffer : module.named_buffers(/*recurse=*/false))
  {
    archive.write(buffer.key(), half(buffer.value()), /*is_buffer=*/true);
  }
  for (const auto & child : module.named_children())
  {
    if (child.value()->is_serializable())
    {
      torch::serialize::OutputArchive childArchive(archive.compilation_unit());
      SaveHalfPrecision(*child.value(), childArchive);
      archive.write(child.key(), childArchive);
    }
  }
}

/** The reverse, into float32 tensors. Module::load cannot read it: it adopts a stored tensor's storage (set_)
 *  without its type. */
void
LoadHalfPrecision(torch::nn::Module & module, torch::serialize::InputArchive & archive)
{
  torch::NoGradGuard noGrad;
  const auto read = [&archive](const std::string & key, torch::Tensor & target, bool isBuffer) {
    torch::Tensor stored;
    archive.read(key, stored, isBuffer);
    if (stored.sizes() != target.sizes())
    {
      throw std::runtime_error("entry " + key + " has another shape");
    }
    target.copy_(stored);
  };
  for (auto & parameter : module.named_parameters(/*recurse=*/false))
  {
    read(parameter.key(), parameter.value(), false);
  }
  for (auto & buffer : module.named_buffers(/*recurse=*/false))
  {
    read(buffer.key(), buffer.value(), true);
  }
  for (const auto & child : module.named_children())
  {
    if (child.value()->is_serializable())
    {
      torch::serialize::InputArchive childArchive;
      archive.read(child.key(), childArchive);
      LoadHalfPrecision(*child.value(), childArchive);
    }
  }
}

} // namespace

WeightStorage
ParseWeightStorage(const std::string & name)
{
  for (const auto storage : { WeightStorage::Float32, WeightStorage::Float16 })
  {
    if (name == ToString(storage))
    {
      return storage;
    }
  }
  throw std::invalid_argument("unknown weight storage '" + name + "' (expected float32 or float16)");
}

std::string
ToString(WeightStorage storage)
{
  return storage == WeightStorage::Float16 ? "float16" : "float32";
}

void
SaveModel(const Model & trained, const std::filesystem::path & path)
{
  // A file holds CPU tensors whatever device trained them, so that every build reads it.
  const auto parameters = trained.network->parameters();
  const bool onCPU = parameters.empty() || parameters.front().device().is_cpu();
  const Model model = onCPU ? trained : CloneModel(trained);
  torch::serialize::OutputArchive archive;
  WriteString(archive, FormatKey, FormatName);
  const bool half = model.metadata.weightStorage == WeightStorage::Float16;
  const bool fine = static_cast<bool>(model.fineUpdate);
  const int64_t version = fine ? FormatVersion : half ? HalfFormatVersion : Float32FormatVersion;
  archive.write("uraft.format_version", c10::IValue(version));
  WriteString(archive, "uraft.variant", ToString(model.metadata.variant));
  archive.write("uraft.iterations", c10::IValue(static_cast<int64_t>(model.metadata.iterations)));
  archive.write("uraft.normalization.lower", c10::IValue(model.metadata.normalization.lowerPercentile));
  archive.write("uraft.normalization.upper", c10::IValue(model.metadata.normalization.upperPercentile));
  WriteString(archive, "uraft.training_data", model.metadata.trainingData);
  archive.write("uraft.training_steps", c10::IValue(model.metadata.trainingSteps));
  WriteString(archive, "uraft.project_version", model.metadata.projectVersion);
  WriteString(archive, "uraft.created", model.metadata.created);
  if (version >= HalfFormatVersion)
  {
    WriteString(archive, "uraft.weight_storage", ToString(model.metadata.weightStorage));
  }
  const auto save = [half, &archive](const torch::nn::Module & module, const std::string & key) {
    torch::serialize::OutputArchive weights;
    if (half)
    {
      SaveHalfPrecision(module, weights);
    }
    else
    {
      module.save(weights);
    }
    archive.write(key, weights);
  };
  save(*model.network, "uraft.weights");
  if (fine)
  {
    archive.write("uraft.fine_update_iterations", c10::IValue(static_cast<int64_t>(model.metadata.fineUpdateIterations)));
    save(*model.fineUpdate, "uraft.fine_update");
  }

  // Written beside the target and renamed, so a reader never sees half a file.
  auto temporary = path;
  temporary += ".partial-" + std::to_string(::getpid());
  try
  {
    archive.save_to(temporary.string());
    std::filesystem::rename(temporary, path);
  }
  catch (const std::exception & error)
  {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error("cannot write model " + path.string() + ": " + FirstLine(error.what()));
  }
}

Model
LoadModel(const std::filesystem::path & path)
{
  if (!std::filesystem::is_regular_file(path))
  {
    throw std::runtime_error("model file " + path.string() + " does not exist");
  }
  torch::serialize::InputArchive archive;
  try
  {
    archive.load_from(path.string(), torch::Device(torch::kCPU));
  }
  catch (const std::exception &)
  {
    throw std::runtime_error(path.string() + " is not a U-RAFT model file (unreadable or truncated archive)");
  }
  Model model;
  bool hasFineUpdate = false;
  try
  {
    if (ReadString(archive, FormatKey) != FormatName)
    {
      throw std::runtime_error("foreign format tag");
    }
    const auto version = static_cast<int64_t>(ReadNumber(archive, "uraft.format_version"));
    if (version > FormatVersion)
    {
      throw std::runtime_error("format version " + std::to_string(version) + " is newer than this build reads");
    }
    model.metadata.variant = ParseRAFTVariant(ReadString(archive, "uraft.variant"));
    model.metadata.iterations = static_cast<int>(ReadNumber(archive, "uraft.iterations"));
    model.metadata.normalization.lowerPercentile = ReadNumber(archive, "uraft.normalization.lower");
    model.metadata.normalization.upperPercentile = ReadNumber(archive, "uraft.normalization.upper");
    model.metadata.trainingData = ReadString(archive, "uraft.training_data");
    model.metadata.trainingSteps = static_cast<int64_t>(ReadNumber(archive, "uraft.training_steps"));
    model.metadata.projectVersion = ReadString(archive, "uraft.project_version");
    model.metadata.created = ReadString(archive, "uraft.created");
    if (version >= HalfFormatVersion)
    {
      model.metadata.weightStorage = ParseWeightStorage(ReadString(archive, "uraft.weight_storage"));
    }
    hasFineUpdate = version >= FormatVersion;
    if (hasFineUpdate)
    {
      model.metadata.fineUpdateIterations = static_cast<int>(ReadNumber(archive, "uraft.fine_update_iterations"));
    }
  }
  catch (const std::exception & error)
  {
    throw std::runtime_error(path.string() + " is not a U-RAFT model file (" + FirstLine(error.what()) + ")");
  }
  model.network = RAFT(RAFTConfiguration::For(model.metadata.variant));
  const auto load = [&archive, &model](torch::nn::Module & module, const std::string & key) {
    torch::serialize::InputArchive weights;
    if (!archive.try_read(key, weights))
    {
      throw std::runtime_error("no " + key);
    }
    if (model.metadata.weightStorage == WeightStorage::Float16)
    {
      LoadHalfPrecision(module, weights);
    }
    else
    {
      module.load(weights);
    }
  };
  try
  {
    load(*model.network, "uraft.weights");
    if (hasFineUpdate)
    {
      model.fineUpdate = FineUpdateBlock();
      load(*model.fineUpdate, "uraft.fine_update");
      model.fineUpdate->eval();
    }
  }
  catch (const std::exception & error)
  {
    throw std::runtime_error(path.string() + ": weights do not match a " + ToString(model.metadata.variant) +
                             " U-RAFT network (" + FirstLine(error.what()) + ")");
  }
  model.network->eval();
  return model;
}

std::filesystem::path
ShippedModelPath(const std::string & fileName)
{
  // The build tree mirrors the install tree: <prefix>/bin beside <prefix>/share/URAFT/Models.
  std::error_code error;
  const auto executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error)
  {
    return {};
  }
  const auto candidate = executable.parent_path().parent_path() / "share" / "URAFT" / "Models" / fileName;
  return std::filesystem::is_regular_file(candidate) ? candidate : std::filesystem::path();
}

std::filesystem::path
DefaultModelPath()
{
  if (const char * environment = std::getenv("URAFT_MODEL"); environment && *environment)
  {
    return environment;
  }
  if (auto shipped = ShippedModelPath(ShippedSmallModelFileName); !shipped.empty())
  {
    return shipped;
  }
  throw std::runtime_error(std::string("no default model found (looked for ") + ShippedSmallModelFileName +
                           " under share/URAFT/Models beside the executable's folder; set URAFT_MODEL or pass --model)");
}

namespace
{

void
CopyModuleWeights(const torch::nn::Module & source, torch::nn::Module & target)
{
  torch::NoGradGuard noGrad;
  const auto parameters = source.parameters();
  auto targetParameters = target.parameters();
  const auto buffers = source.buffers();
  auto targetBuffers = target.buffers();
  if (parameters.size() != targetParameters.size() || buffers.size() != targetBuffers.size())
  {
    throw std::invalid_argument("CopyWeights: the networks have different architectures");
  }
  for (std::size_t i = 0; i < targetParameters.size(); ++i)
  {
    targetParameters[i].copy_(parameters[i]);
  }
  for (std::size_t i = 0; i < targetBuffers.size(); ++i)
  {
    targetBuffers[i].copy_(buffers[i]);
  }
}

} // namespace

void
CopyWeights(const Model & source, Model & target)
{
  if (static_cast<bool>(source.fineUpdate) != static_cast<bool>(target.fineUpdate))
  {
    throw std::invalid_argument("CopyWeights: one model has a fine update and the other none");
  }
  CopyModuleWeights(*source.network, *target.network);
  if (source.fineUpdate)
  {
    CopyModuleWeights(*source.fineUpdate, *target.fineUpdate);
  }
}

Model
UntrainedCopy(const Model & model)
{
  Model copy = model;
  copy.network = RAFT(model.network->Configuration());
  if (model.fineUpdate)
  {
    copy.fineUpdate = FineUpdateBlock();
  }
  return copy;
}

Model
CloneModel(const Model & model)
{
  Model copy = UntrainedCopy(model);
  CopyWeights(model, copy);
  copy.network->train(model.network->is_training());
  if (model.fineUpdate)
  {
    copy.fineUpdate->train(model.fineUpdate->is_training());
  }
  return copy;
}

} // namespace uraft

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
constexpr int64_t FormatVersion = 2; // 2: optional float16 weights (uraft.weight_storage)
constexpr int64_t Float32FormatVersion = 1; // what float32 files still carry, so older builds read them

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
  archive.write("uraft.format_version", c10::IValue(half ? FormatVersion : Float32FormatVersion));
  WriteString(archive, "uraft.variant", ToString(model.metadata.variant));
  archive.write("uraft.iterations", c10::IValue(static_cast<int64_t>(model.metadata.iterations)));
  archive.write("uraft.normalization.lower", c10::IValue(model.metadata.normalization.lowerPercentile));
  archive.write("uraft.normalization.upper", c10::IValue(model.metadata.normalization.upperPercentile));
  WriteString(archive, "uraft.training_data", model.metadata.trainingData);
  archive.write("uraft.training_steps", c10::IValue(model.metadata.trainingSteps));
  WriteString(archive, "uraft.project_version", model.metadata.projectVersion);
  WriteString(archive, "uraft.created", model.metadata.created);
  torch::serialize::OutputArchive weights;
  if (half)
  {
    WriteString(archive, "uraft.weight_storage", ToString(WeightStorage::Float16));
    SaveHalfPrecision(*model.network, weights);
  }
  else
  {
    model.network->save(weights);
  }
  archive.write("uraft.weights", weights);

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
    if (version >= 2)
    {
      model.metadata.weightStorage = ParseWeightStorage(ReadString(archive, "uraft.weight_storage"));
    }
  }
  catch (const std::exception & error)
  {
    throw std::runtime_error(path.string() + " is not a U-RAFT model file (" + FirstLine(error.what()) + ")");
  }
  model.network = RAFT(RAFTConfiguration::For(model.metadata.variant));
  try
  {
    torch::serialize::InputArchive weights;
    if (!archive.try_read("uraft.weights", weights))
    {
      throw std::runtime_error("no weights");
    }
    if (model.metadata.weightStorage == WeightStorage::Float16)
    {
      LoadHalfPrecision(*model.network, weights);
    }
    else
    {
      model.network->load(weights);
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

void
CopyWeights(const Model & source, Model & target)
{
  torch::NoGradGuard noGrad;
  const auto parameters = source.network->parameters();
  auto targetParameters = target.network->parameters();
  const auto buffers = source.network->buffers();
  auto targetBuffers = target.network->buffers();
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

Model
CloneModel(const Model & model)
{
  Model copy = model;
  copy.network = RAFT(model.network->Configuration());
  CopyWeights(model, copy);
  copy.network->train(model.network->is_training());
  return copy;
}

} // namespace uraft

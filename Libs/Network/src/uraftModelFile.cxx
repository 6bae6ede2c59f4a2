#include "uraftModelFile.h"

#include <torch/serialize.h>

#include <cstdlib>
#include <fstream>
#include <unistd.h>

namespace uraft
{
namespace
{

constexpr const char * DefaultModelFileName = "uraft-small.pt";
constexpr const char * FormatKey = "uraft.format";
constexpr const char * FormatName = "U-RAFT model";
constexpr int64_t FormatVersion = 1;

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

} // namespace

void
SaveModel(const Model & model, const std::filesystem::path & path)
{
  torch::serialize::OutputArchive archive;
  WriteString(archive, FormatKey, FormatName);
  archive.write("uraft.format_version", c10::IValue(FormatVersion));
  WriteString(archive, "uraft.variant", ToString(model.metadata.variant));
  archive.write("uraft.iterations", c10::IValue(static_cast<int64_t>(model.metadata.iterations)));
  archive.write("uraft.normalization.lower", c10::IValue(model.metadata.normalization.lowerPercentile));
  archive.write("uraft.normalization.upper", c10::IValue(model.metadata.normalization.upperPercentile));
  WriteString(archive, "uraft.training_data", model.metadata.trainingData);
  archive.write("uraft.training_steps", c10::IValue(model.metadata.trainingSteps));
  WriteString(archive, "uraft.project_version", model.metadata.projectVersion);
  WriteString(archive, "uraft.created", model.metadata.created);
  torch::serialize::OutputArchive weights;
  model.network->save(weights);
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
    archive.load_from(path.string());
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
    model.network->load(weights);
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
DefaultModelPath()
{
  if (const char * environment = std::getenv("URAFT_MODEL"); environment && *environment)
  {
    return environment;
  }
  // The build tree mirrors the install tree: <prefix>/bin beside <prefix>/share/URAFT/Models.
  std::error_code error;
  const auto executable = std::filesystem::read_symlink("/proc/self/exe", error);
  std::vector<std::filesystem::path> candidates;
  if (!error)
  {
    candidates.push_back(executable.parent_path().parent_path() / "share" / "URAFT" / "Models" / DefaultModelFileName);
  }
  for (const auto & candidate : candidates)
  {
    if (std::filesystem::is_regular_file(candidate))
    {
      return candidate;
    }
  }
  throw std::runtime_error(std::string("no default model found (looked for ") + DefaultModelFileName +
                           " under share/URAFT/Models beside the executable's folder; set URAFT_MODEL or pass --model)");
}

} // namespace uraft

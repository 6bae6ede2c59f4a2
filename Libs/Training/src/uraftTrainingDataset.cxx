#include "uraftTrainingDataset.h"

#include "uraftAtomicOutput.h"

#include <torch/serialize.h>

#include <stdexcept>
#include <string>

namespace uraft
{
namespace
{

constexpr const char * FormatKey = "uraft.format";
constexpr const char * FormatName = "U-RAFT training data set";
constexpr int64_t FormatVersion = 1;

std::string
FirstLine(const std::string & text)
{
  return text.substr(0, text.find('\n'));
}

/** The stored form of intensities and flows: float16 halves the file, far below the images' own quantisation. */
torch::Tensor
Stored(const torch::Tensor & tensor)
{
  return tensor.is_floating_point() ? tensor.detach().to(torch::kCPU, torch::kHalf).contiguous()
                                    : tensor.detach().to(torch::kCPU).contiguous();
}

void
WriteSample(torch::serialize::OutputArchive & archive, const std::string & prefix, const TrainingSample & sample)
{
  archive.write(prefix + ".fixed", Stored(sample.fixed));
  archive.write(prefix + ".moving", Stored(sample.moving));
  archive.write(prefix + ".flow", Stored(sample.trueFlow));
}

TrainingSample
ReadSample(torch::serialize::InputArchive & archive, const std::string & prefix)
{
  TrainingSample sample;
  archive.read(prefix + ".fixed", sample.fixed);
  archive.read(prefix + ".moving", sample.moving);
  archive.read(prefix + ".flow", sample.trueFlow);
  sample.fixed = sample.fixed.to(torch::kFloat);
  sample.moving = sample.moving.to(torch::kFloat);
  sample.trueFlow = sample.trueFlow.to(torch::kFloat);
  if (sample.fixed.dim() != 4 || sample.fixed.sizes() != sample.moving.sizes() || sample.trueFlow.size(1) != 2 ||
      sample.trueFlow.size(0) != sample.fixed.size(0))
  {
    throw std::runtime_error("the " + prefix + " pairs have inconsistent shapes");
  }
  return sample;
}

c10::IValue
ReadValue(torch::serialize::InputArchive & archive, const std::string & key)
{
  c10::IValue value;
  if (!archive.try_read(key, value))
  {
    throw std::runtime_error("missing entry " + key);
  }
  return value;
}

} // namespace

void
WriteTrainingDataset(const TrainingDataset & dataset, const std::filesystem::path & path)
{
  torch::serialize::OutputArchive archive;
  archive.write(FormatKey, c10::IValue(std::string(FormatName)));
  archive.write("uraft.format_version", c10::IValue(FormatVersion));
  archive.write("description", c10::IValue(dataset.description));
  archive.write("simulated_fraction", c10::IValue(dataset.simulatedFraction));
  archive.write("sequence_count", c10::IValue(static_cast<int64_t>(dataset.sequences.size())));
  for (std::size_t i = 0; i < dataset.sequences.size(); ++i)
  {
    archive.write("sequence." + std::to_string(i), Stored(dataset.sequences[i]));
  }
  const bool simulated = dataset.simulated.fixed.defined() && dataset.simulated.fixed.size(0) > 0;
  archive.write("simulated_count", c10::IValue(simulated ? dataset.simulated.fixed.size(0) : int64_t{ 0 }));
  if (simulated)
  {
    WriteSample(archive, "simulated", dataset.simulated);
  }
  archive.write("validation_count", c10::IValue(static_cast<int64_t>(dataset.validation.size())));
  if (!dataset.validation.empty())
  {
    WriteSample(archive, "validation", ConcatenateSamples(dataset.validation));
  }
  try
  {
    AtomicOutput output(path);
    archive.save_to(output.TemporaryPath().string());
    output.Commit();
  }
  catch (const std::exception & error)
  {
    throw std::runtime_error("cannot write training data set " + path.string() + ": " + FirstLine(error.what()));
  }
}

TrainingDataset
ReadTrainingDataset(const std::filesystem::path & path)
{
  if (!std::filesystem::is_regular_file(path))
  {
    throw std::runtime_error("training data set " + path.string() + " does not exist");
  }
  torch::serialize::InputArchive archive;
  try
  {
    archive.load_from(path.string(), torch::Device(torch::kCPU));
  }
  catch (const std::exception &)
  {
    throw std::runtime_error(path.string() + " is not a U-RAFT training data set (unreadable or truncated archive)");
  }
  TrainingDataset dataset;
  try
  {
    const auto format = ReadValue(archive, FormatKey);
    if (!format.isString() || format.toStringRef() != FormatName)
    {
      throw std::runtime_error("foreign format tag");
    }
    if (ReadValue(archive, "uraft.format_version").toInt() > FormatVersion)
    {
      throw std::runtime_error("a newer format than this build reads");
    }
    dataset.description = ReadValue(archive, "description").toStringRef();
    dataset.simulatedFraction = ReadValue(archive, "simulated_fraction").toDouble();
    const int64_t sequences = ReadValue(archive, "sequence_count").toInt();
    for (int64_t i = 0; i < sequences; ++i)
    {
      torch::Tensor frames;
      archive.read("sequence." + std::to_string(i), frames);
      if (frames.dim() != 3)
      {
        throw std::runtime_error("sequence " + std::to_string(i) + " is not a (T, H, W) tensor");
      }
      dataset.sequences.push_back(frames.is_floating_point() ? frames.to(torch::kFloat) : frames);
    }
    if (ReadValue(archive, "simulated_count").toInt() > 0)
    {
      dataset.simulated = ReadSample(archive, "simulated");
    }
    if (ReadValue(archive, "validation_count").toInt() > 0)
    {
      const auto validation = ReadSample(archive, "validation");
      for (int64_t i = 0; i < validation.fixed.size(0); ++i)
      {
        dataset.validation.push_back(TrainingSample{ validation.fixed.slice(0, i, i + 1),
                                                     validation.moving.slice(0, i, i + 1),
                                                     validation.trueFlow.slice(0, i, i + 1) });
      }
    }
  }
  catch (const std::exception & error)
  {
    throw std::runtime_error(path.string() + " is not a U-RAFT training data set (" + FirstLine(error.what()) + ")");
  }
  return dataset;
}

SampleSource
MakeDatasetSource(const TrainingDataset & dataset, const SequencePairOptions & recorded)
{
  std::vector<std::pair<SampleSource, double>> sources;
  const bool simulated = dataset.simulated.fixed.defined() && dataset.simulated.fixed.size(0) > 0;
  const double simulatedShare = dataset.sequences.empty() ? 1.0 : (simulated ? dataset.simulatedFraction : 0.0);
  if (simulated && simulatedShare > 0.0)
  {
    if (dataset.simulated.fixed.size(2) != recorded.size || dataset.simulated.fixed.size(3) != recorded.size)
    {
      throw std::invalid_argument("the data set's simulated pairs are " + std::to_string(dataset.simulated.fixed.size(3)) +
                                  " px, not the crop size " + std::to_string(recorded.size));
    }
    sources.emplace_back(MakePoolSource(dataset.simulated, recorded.batchSize), simulatedShare);
  }
  if (!dataset.sequences.empty() && simulatedShare < 1.0)
  {
    sources.emplace_back(MakeSequencePairSource(dataset.sequences, recorded), 1.0 - simulatedShare);
  }
  if (sources.empty())
  {
    throw std::invalid_argument("the data set holds no training pairs");
  }
  return MixSources(std::move(sources));
}

} // namespace uraft

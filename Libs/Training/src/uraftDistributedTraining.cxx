#include "uraftDistributedTraining.h"

#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#if URAFT_HAS_C10D_GLOO
#  include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#  include <torch/csrc/distributed/c10d/TCPStore.hpp>
#endif

namespace uraft
{
namespace
{

std::string
FirstLine(const std::string & text)
{
  return text.substr(0, text.find('\n'));
}

int
IntegerVariable(const char * name, int fallback)
{
  const char * text = std::getenv(name);
  if (text == nullptr || *text == '\0')
  {
    return fallback;
  }
  char * end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 0 || value > std::numeric_limits<int>::max())
  {
    throw std::invalid_argument(std::string(name) + "='" + text + "' is not a non-negative integer");
  }
  return static_cast<int>(value);
}

#if URAFT_HAS_C10D_GLOO

bool
IsLoopback(const std::string & address)
{
  return address == "localhost" || address.rfind("127.", 0) == 0 || address == "::1";
}

class GlooCommunicator : public ProcessGroupCommunicator
{
public:
  explicit GlooCommunicator(const DistributedSettings & settings)
    : m_Settings(settings)
  {
    const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(settings.timeout);
    c10d::TCPStoreOptions storeOptions;
    storeOptions.port = static_cast<std::uint16_t>(settings.masterPort);
    storeOptions.isServer = settings.rank == 0;
    storeOptions.numWorkers = static_cast<std::size_t>(settings.worldSize);
    storeOptions.waitWorkers = true;
    storeOptions.timeout = timeout;
    auto options = c10d::ProcessGroupGloo::Options::create(timeout);
    // As PyTorch: GLOO_SOCKET_IFNAME names the interface; a loopback master means a run on this machine.
    if (const char * interface = std::getenv("GLOO_SOCKET_IFNAME"); interface != nullptr && *interface != '\0')
    {
      options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(interface));
    }
    else if (IsLoopback(settings.masterAddress))
    {
      options->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    }
    else
    {
      options->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    }
    options->threads = 1;
    m_Store = c10::make_intrusive<c10d::TCPStore>(settings.masterAddress, storeOptions);
    m_Group = c10::make_intrusive<c10d::ProcessGroupGloo>(m_Store, settings.rank, settings.worldSize, options);
  }

  int Rank() const override { return m_Settings.rank; }
  int WorldSize() const override { return m_Settings.worldSize; }

  void AverageGradients(const std::vector<torch::Tensor> & parameters) override
  {
    std::vector<torch::Tensor> gradients;
    int64_t elements = 0;
    for (const auto & parameter : parameters)
    {
      if (parameter.grad().defined())
      {
        gradients.push_back(parameter.grad());
        elements += parameter.grad().numel();
      }
    }
    // Ranks that disagree on what has a gradient would all-reduce buffers of different lengths.
    const auto count = static_cast<double>(gradients.size());
    auto agreement = torch::tensor({ count, static_cast<double>(elements), -count, -static_cast<double>(elements) },
                                   torch::kDouble);
    Reduce(agreement, c10d::ReduceOp::MAX);
    if (agreement[0].item<double>() != -agreement[2].item<double>() ||
        agreement[1].item<double>() != -agreement[3].item<double>())
    {
      throw std::runtime_error("distributed training: the ranks' networks have different gradients (another model or "
                               "options on some rank)");
    }
    if (gradients.empty())
    {
      return;
    }
    std::vector<torch::Tensor> flat;
    for (const auto & gradient : gradients)
    {
      flat.push_back(gradient.detach().to(torch::kCPU, torch::kFloat).reshape({ -1 }));
    }
    auto bucket = torch::cat(flat);
    Reduce(bucket, c10d::ReduceOp::SUM);
    bucket.div_(static_cast<double>(m_Settings.worldSize));
    int64_t offset = 0;
    torch::NoGradGuard noGrad;
    for (auto & gradient : gradients)
    {
      const int64_t size = gradient.numel();
      gradient.copy_(bucket.slice(0, offset, offset + size).view_as(gradient));
      offset += size;
    }
  }

  void Broadcast(const std::vector<torch::Tensor> & tensors) override
  {
    torch::NoGradGuard noGrad;
    for (const auto & tensor : tensors)
    {
      std::vector<at::Tensor> buffer{ tensor.detach().to(torch::kCPU).contiguous().clone() };
      c10d::BroadcastOptions options;
      options.rootRank = 0;
      Wait(m_Group->broadcast(buffer, options), "broadcast");
      tensor.copy_(buffer.front());
    }
  }

private:
  void Reduce(torch::Tensor & tensor, c10d::ReduceOp operation)
  {
    std::vector<at::Tensor> buffer{ tensor };
    c10d::AllreduceOptions options;
    options.reduceOp = operation;
    Wait(m_Group->allreduce(buffer, options), "all-reduce");
  }

  void Wait(const c10::intrusive_ptr<c10d::Work> & work, const char * what)
  {
    try
    {
      work->wait(std::chrono::duration_cast<std::chrono::milliseconds>(m_Settings.timeout));
    }
    catch (const std::exception & error)
    {
      throw std::runtime_error(std::string("distributed training: the ") + what + " of rank " +
                               std::to_string(m_Settings.rank) + " failed: a peer stopped or did not answer within " +
                               std::to_string(m_Settings.timeout.count()) + " s (" + FirstLine(error.what()) + ")");
    }
  }

  DistributedSettings m_Settings;
  c10::intrusive_ptr<c10d::Store> m_Store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> m_Group;
};

#endif

} // namespace

DistributedSettings
DistributedSettingsFromEnvironment(DistributedSettings defaults)
{
  if (const char * address = std::getenv("MASTER_ADDR"); address != nullptr && *address != '\0')
  {
    defaults.masterAddress = address;
  }
  defaults.masterPort = IntegerVariable("MASTER_PORT", defaults.masterPort);
  defaults.worldSize = IntegerVariable("WORLD_SIZE", defaults.worldSize);
  defaults.rank = IntegerVariable("RANK", defaults.rank);
  defaults.localRank = IntegerVariable("LOCAL_RANK", defaults.localRank);
  return defaults;
}

void
CheckDistributedSettings(const DistributedSettings & settings)
{
  if (settings.worldSize < 1)
  {
    throw std::invalid_argument("the world size must be at least 1");
  }
  if (settings.rank < 0 || settings.rank >= settings.worldSize)
  {
    throw std::invalid_argument("rank " + std::to_string(settings.rank) + " lies outside a world of " +
                                std::to_string(settings.worldSize));
  }
  if (settings.masterPort < 1 || settings.masterPort > 65535)
  {
    throw std::invalid_argument("master port " + std::to_string(settings.masterPort) + " is not a TCP port");
  }
  if (settings.timeout.count() < 1)
  {
    throw std::invalid_argument("the distributed timeout must be at least 1 s");
  }
}

bool
HasDistributedTraining()
{
  return URAFT_HAS_C10D_GLOO != 0;
}

std::shared_ptr<ProcessGroupCommunicator>
JoinProcessGroup(const DistributedSettings & settings)
{
  CheckDistributedSettings(settings);
#if URAFT_HAS_C10D_GLOO
  try
  {
    return std::make_shared<GlooCommunicator>(settings);
  }
  catch (const std::exception & error)
  {
    throw std::runtime_error("distributed training: rank " + std::to_string(settings.rank) + " of " +
                             std::to_string(settings.worldSize) + " could not join the run at " +
                             settings.masterAddress + ":" + std::to_string(settings.masterPort) + " within " +
                             std::to_string(settings.timeout.count()) + " s (" + FirstLine(error.what()) + ")");
  }
#else
  throw std::runtime_error("distributed training: this build has no c10d Gloo process group (build with LibTorch's "
                           "distributed headers and libgloo-dev)");
#endif
}

std::uint64_t
RankSeed(std::uint64_t seed, int rank)
{
  if (rank == 0)
  {
    return seed;
  }
  // SplitMix64's finaliser: neighbouring ranks get unrelated streams.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(rank);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

} // namespace uraft

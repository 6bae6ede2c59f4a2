#ifndef uraftDistributedTraining_h
#define uraftDistributedTraining_h

#include <torch/torch.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace uraft
{

/** Where a process stands in a data-parallel run, in PyTorch's terms, so that torchrun and Slurm launch scripts
 *  work unchanged. */
struct DistributedSettings
{
  std::string masterAddress = "127.0.0.1"; ///< MASTER_ADDR: the host of rank 0, which serves the rendezvous
  int masterPort = 29500;                   ///< MASTER_PORT
  int worldSize = 1;                        ///< WORLD_SIZE: processes in the run
  int rank = 0;                             ///< RANK: this process, 0 to worldSize - 1
  int localRank = 0;                        ///< LOCAL_RANK: this process on its machine (its CUDA device)
  std::chrono::seconds timeout{ 300 };      ///< longest wait for a peer, at the rendezvous and every all-reduce

  bool IsDistributed() const { return worldSize > 1; }
};

/** `defaults` with what MASTER_ADDR, MASTER_PORT, WORLD_SIZE, RANK and LOCAL_RANK set; throws
 *  std::invalid_argument naming a malformed variable. */
DistributedSettings DistributedSettingsFromEnvironment(DistributedSettings defaults = {});

/** Throws std::invalid_argument unless the rank lies in the world and the port and timeout are valid. */
void CheckDistributedSettings(const DistributedSettings & settings);

/** The collective operations a data-parallel trainer needs; the trainer's swappable part for them. */
class ProcessGroupCommunicator
{
public:
  virtual ~ProcessGroupCommunicator() = default;
  virtual int Rank() const = 0;
  virtual int WorldSize() const = 0;
  /** Replaces every defined gradient of `parameters` by its mean over the ranks, as one flat bucket. Every rank
   *  must pass the same parameters with the same defined gradients; throws std::runtime_error otherwise, or when a
   *  rank stops answering. */
  virtual void AverageGradients(const std::vector<torch::Tensor> & parameters) = 0;
  /** Copies rank 0's values into every rank's tensors, which have the same shapes. */
  virtual void Broadcast(const std::vector<torch::Tensor> & tensors) = 0;
};

/** True when this build has c10d's Gloo process group (LibTorch's distributed headers and libgloo-dev). */
bool HasDistributedTraining();

/** Joins the run: rank 0 serves a c10d TCPStore at masterAddress:masterPort, every rank connects to it and builds
 *  a ProcessGroupGloo on the interface that reaches the master. Throws std::runtime_error with a one-line message
 *  when a peer does not arrive within settings.timeout, or where this build has no distributed training. */
std::shared_ptr<ProcessGroupCommunicator> JoinProcessGroup(const DistributedSettings & settings);

/** The generator seed of `rank` in a run seeded with `seed`: rank 0 keeps the seed, so that a single process is
 *  the run it was before; the others draw their own shard of the samples. */
std::uint64_t RankSeed(std::uint64_t seed, int rank);

} // namespace uraft

#endif

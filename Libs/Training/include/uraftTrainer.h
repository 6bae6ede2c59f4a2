#ifndef uraftTrainer_h
#define uraftTrainer_h

#include "uraftDistributedTraining.h"
#include "uraftModelFile.h"
#include "uraftTrainingSample.h"
#include "uraftUnsupervisedLoss.h"

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>

namespace uraft
{

struct TrainingOptions
{
  int64_t steps = 2000;
  int iterations = 8;            ///< GRU iterations per training forward pass
  int validationIterations = 12; ///< GRU iterations when validating
  double learningRate = 4e-4;    ///< peak of the one-cycle schedule
  double weightDecay = 1e-4;     ///< AdamW
  double gradientClip = 1.0;     ///< max gradient norm
  double warmupFraction = 0.05;  ///< share of steps rising to the peak rate
  /** Share of training pairs whose refinement starts from a random smooth flow instead of zero. A network trained
   *  only from zero may learn a first jump that ignores where it starts, so that warm starts in sequences drift;
   *  random starts ask the update to correct the current estimate (Docs/Notebook.md: what it did so far). */
  double perturbedStartFraction = 0.0;
  double perturbedStartAmplitude = 4.0; ///< pixels: largest component of the random starting flow
  /** Warp pairs: each batch's fixed images and their warp by a random smooth flow, augmented independently. The
   *  correspondence comes from the warp, not from labels. RAFT's L1 sequence loss against the warp, of this weight
   *  (0 disables it), teaches the update to follow the correlation, which the spatial transformer's loss alone did
   *  not teach on a CPU budget (Docs/Notebook.md). */
  double warpFlowWeight = 0.0;
  double warpPairAmplitude = 12.0; ///< pixels: largest component of the random warp
  /** When positive (and below warpPairAmplitude), each warp pair's amplitude is drawn log-uniformly between this and
   *  warpPairAmplitude, so that sub-pixel motions are as frequent as large ones (a fixed large amplitude makes them
   *  rare and costs precision). */
  double warpPairMinimumAmplitude = 0.0;
  /** Share of warp-pair batches refined from the known warp plus a random smooth error of up to
   *  perturbedStartAmplitude, as a sequence's warm start from the previous frame is: teaches the update to keep a
   *  good start and correct what is left, with the warp's exact answer. */
  double warpPairWarmStartFraction = 0.0;
  /** Multiplicative noise of each image of a warp pair, standing in for the speckle decorrelation of real motion
   *  (the batches' own speckle augmentation is much weaker). */
  double warpPairSpeckle = 0.25;
  /** Batches that carry a true flow (known-motion pairs of recorded frames: the correspondence comes from a known
   *  warp, not from labels) add RAFT's L1 sequence loss against it, of this weight, to the unsupervised loss; 0
   *  leaves them unsupervised. */
  double knownFlowWeight = 0.0;
  UnsupervisedLossOptions loss;
  AugmentationOptions augmentation;
  /** Terms kept for the runs that used them, not part of the current recipe (Docs/Training.md). */
  struct Experimental
  {
    /** FeatureMatchingLoss on the warp pairs, which teaches the encoder features whose correlation peaks at the
     *  true match; 0 disables it. */
    double featureMatchingWeight = 0.0;
  } experimental;
  int64_t validationInterval = 100; ///< steps between validation EPEs (0 disables)
  int64_t checkpointInterval = 100; ///< steps between checkpoints (0 disables)
  std::filesystem::path checkpointDirectory; ///< empty disables checkpoints and resuming
  std::filesystem::path logFile;             ///< CSV, one line per step; empty disables
  uint64_t seed = 1;
  torch::Device device = torch::kCPU; ///< where the network trains; batches are drawn and augmented on the CPU
};

/** Learning rate of step `step` under the linear one-cycle schedule (as RAFT: peak/25 rising to the peak over
 *  the warm-up, then falling linearly to peak/25e4). LibTorch's C++ API has no OneCycleLR. */
double OneCycleLearningRate(int64_t step, int64_t steps, double peak, double warmupFraction);

/** A smooth random flow (batch, 2, height, width) in pixels: uniform values in [-amplitude, amplitude] on a 3 x 3
 *  lattice, bilinearly interpolated (the starting flows of perturbedStartFraction). */
torch::Tensor RandomSmoothFlow(int64_t batch, int64_t height, int64_t width, double amplitude, std::mt19937_64 & random);

struct TrainingProgress
{
  int64_t step = 0; ///< steps done
  double loss = 0.0;
  double similarity = 0.0; ///< 1 - MS-SSIM of the fixed image (final iteration)
  double smoothness = 0.0;
  double featureMatching = 0.0; ///< FeatureMatchingLoss on the warp pairs (0 when they are not used)
  double warpFlowError = 0.0;   ///< L1 sequence loss of the flow on the warp pairs, else on a labelled batch (px)
  double learningRate = 0.0;
  double validationEPE = -1.0; ///< pixels; negative when not validated at this step
  double seconds = 0.0;        ///< since the start of this run
};

/** Unsupervised U-RAFT training: cyclic MS-SSIM loss through the spatial transformer plus smoothness, over the
 *  GRU iterations; AdamW with a one-cycle schedule and gradient clipping; checkpoints that resume exactly.
 *  Data-parallel with a communicator: every rank draws its own batches and averages its gradients with the
 *  others' before each update, so that the ranks keep one model; rank 0 alone validates and writes the log and the
 *  checkpoints. */
class Trainer
{
public:
  Trainer(Model model, TrainingOptions options, SampleSource source, std::vector<TrainingSample> validation);
  ~Trainer();

  /** Makes this trainer one rank of a data-parallel run: takes rank 0's weights, and draws batches from the rank's
   *  own seed (RankSeed). Call before Resume and Run. */
  void SetCommunicator(std::shared_ptr<ProcessGroupCommunicator> communicator);
  /** Whether this trainer validates and writes (a single process, or rank 0). */
  bool IsLeader() const { return !m_Communicator || m_Communicator->Rank() == 0; }

  /** Restores the latest checkpoint of checkpointDirectory; false when there is none. In a data-parallel run rank 0
   *  reads it and sends it to the others, whatever the world size that wrote it: the schedule continues at its
   *  step, and ranks other than 0 draw from their seed at that step. */
  bool Resume();
  /** Trains up to options.steps, calling `onStep` after every step. */
  void Run(const std::function<void(const TrainingProgress &)> & onStep = {});
  /** One optimisation step on a batch; returns its loss terms. */
  LossValue Step(const TrainingSample & sample);
  /** Mean end-point error (pixels) over the validation samples. */
  double Validate();

  int64_t CompletedSteps() const { return m_Step; }
  const Model & GetModel() const { return m_Model; }

private:
  void SaveCheckpoint() const;
  /** Rank 0's weights, optimiser state and step on every rank (after a resume, or at the start). */
  void ShareLeaderState();
  /** For `fraction` of the calls a random smooth flow shaped as `like` (N, 2, H, W) of up to perturbedStartAmplitude,
   *  else undefined: the starts of perturbedStartFraction and the warm-start errors of warpPairWarmStartFraction. */
  torch::Tensor PerturbedStart(double fraction, const torch::Tensor & like);
  /** The random smooth warp (N, 2, H, W) of a batch of warp pairs, pixels. */
  torch::Tensor WarpPairFlow(const torch::Tensor & images);
  /** The warp-pair terms for `images` (raw, N x 1 x H x W): adds them to `value` with their weights. */
  void AddWarpPairTerms(const torch::Tensor & images, LossValue & value);

  Model m_Model;
  TrainingOptions m_Options;
  SampleSource m_Source;
  std::vector<TrainingSample> m_Validation;
  std::unique_ptr<torch::optim::AdamW> m_Optimizer;
  std::mt19937_64 m_Random;
  int64_t m_Step = 0;
  std::ofstream m_Log;
  std::shared_ptr<ProcessGroupCommunicator> m_Communicator;
};

/** Mean end-point error (pixels) of `model` on labelled samples, on the model's device. */
double EndPointError(RAFT & model, const std::vector<TrainingSample> & samples, int iterations);

} // namespace uraft

#endif

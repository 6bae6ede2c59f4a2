#ifndef uraftTrainingSample_h
#define uraftTrainingSample_h

#include <torch/torch.h>

#include <functional>
#include <random>

namespace uraft
{

/** A batch of image pairs for training or validation. */
struct TrainingSample
{
  torch::Tensor fixed;    ///< (N, 1, H, W), raw intensities; H and W multiples of 8
  torch::Tensor moving;   ///< (N, 1, H, W)
  torch::Tensor trueFlow; ///< (N, 2, H, W) pixels, fixed(x) ~ moving(x + u(x)); undefined for unlabelled data
};

/** Uniform in [low, high) from the generator's bits: the same on every standard library, whose
 *  std::uniform_real_distribution differ. */
double Uniform(std::mt19937_64 & random, double low, double high);

/** Uniform in [0, count). */
int64_t UniformIndex(std::mt19937_64 & random, int64_t count);

/** Draws a training batch; the trainer owns the random generator so a run is reproducible and resumable. */
using SampleSource = std::function<TrainingSample(std::mt19937_64 & random)>;

struct AugmentationOptions
{
  double flipProbability = 0.5;  ///< left-right flip (depth is never flipped: it is physical)
  double swapProbability = 0.5;  ///< exchange fixed and moving (unlabelled samples only)
  double gainRange = 0.3;        ///< per-image gain in [1 - r, 1 + r]
  double gammaRange = 0.25;      ///< per-image gamma in [1 - r, 1 + r] on intensities scaled to [0, 1]
  double speckleStandardDeviation = 0.08; ///< multiplicative noise, independent per image
};

/** Photometric and geometric augmentation that keeps the true flow consistent. */
TrainingSample Augment(const TrainingSample & sample, std::mt19937_64 & random, const AugmentationOptions & options);

/** Concatenates samples along the batch axis. */
TrainingSample ConcatenateSamples(const std::vector<TrainingSample> & samples);

} // namespace uraft

#endif

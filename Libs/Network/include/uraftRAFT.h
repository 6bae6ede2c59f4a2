#ifndef uraftRAFT_h
#define uraftRAFT_h

#include "uraftFeatureEncoder.h"
#include "uraftOnDemandCorrelation.h"
#include "uraftRAFTConfiguration.h"
#include "uraftUpdateBlock.h"

#include <torch/torch.h>

#include <vector>

namespace uraft
{

/** The fixed image's encoding, computed once and reused for every moving image of a sequence. */
struct FixedImageEncoding
{
  torch::Tensor features; ///< (N, D, H/8, W/8) correlation features
  torch::Tensor hidden;   ///< initial GRU state (tanh of the context network's first part)
  torch::Tensor context;  ///< GRU input (relu of the second part)
};

struct RAFTPrediction
{
  std::vector<torch::Tensor> flows; ///< full-resolution flow (N, 2, H, W) in pixels, x then y, per iteration kept
  torch::Tensor lowResolutionFlow;  ///< final flow at 1/8 resolution in feature pixels (for warm starts)
  int iterationsRun = 0;
};

/** RAFT (Teed & Deng 2020) for one-channel images. The flow u maps the fixed image onto the moving one in the
 *  ITK sense, fixed(x) ~ moving(x + u(x)), in pixels. Inputs are normalised images (see ImagePreprocessing)
 *  whose height and width are multiples of 8. */
class RAFTImpl : public torch::nn::Module
{
public:
  explicit RAFTImpl(const RAFTConfiguration & configuration);

  /** Runs `iterations` refinement steps. `initialFlow` (N, 2, H, W, pixels) warm-starts the estimate.
   *  With keepAllIterations the flow of every step is returned (training), otherwise only the last. */
  RAFTPrediction forward(const torch::Tensor & fixed,
                         const torch::Tensor & moving,
                         int iterations,
                         const torch::Tensor & initialFlow = {},
                         bool keepAllIterations = true);

  FixedImageEncoding EncodeFixed(const torch::Tensor & fixed);
  torch::Tensor EncodeMoving(const torch::Tensor & moving);
  RAFTPrediction Refine(const FixedImageEncoding & fixed,
                        const torch::Tensor & movingFeatures,
                        int iterations,
                        const torch::Tensor & initialFlow,
                        bool keepAllIterations);

  /** How Refine computes the correlation: the all-pairs volume, on demand, or (Auto, the default) on demand for
   *  feature maps from AutoOnDemandFeaturePixels on. A runtime choice, not stored in model files. */
  void SetCorrelationMode(CorrelationMode mode) { m_CorrelationMode = mode; }
  CorrelationMode GetCorrelationMode() const { return m_CorrelationMode; }

  const RAFTConfiguration & Configuration() const { return m_Configuration; }
  int64_t NumberOfParameters() const;

private:
  torch::Tensor Upsample(const torch::Tensor & flow, const torch::Tensor & mask) const;

  RAFTConfiguration m_Configuration;
  CorrelationMode m_CorrelationMode = CorrelationMode::Auto;
  FeatureEncoder m_FeatureEncoder{ nullptr };
  FeatureEncoder m_ContextEncoder{ nullptr };
  UpdateBlock m_UpdateBlock{ nullptr };
};
TORCH_MODULE(RAFT);

/** Full-resolution flow (N, 2, H, W) to RAFT's 1/8 grid, in feature pixels. */
torch::Tensor DownsampleFlow(const torch::Tensor & flow);

} // namespace uraft

#endif

#ifndef uraftFlowEstimator_h
#define uraftFlowEstimator_h

#include "uraftInferencePrecision.h"
#include "uraftModelFile.h"
#include "uraftNetworkGrid.h"

#include <torch/torch.h>

#include <array>
#include <memory>

namespace uraft
{

/** "cpu" or "cuda" (also "cuda:N"); throws std::runtime_error when CUDA is requested but this LibTorch build or
 *  machine has none. */
torch::Device ParseDevice(const std::string & name);

/** Sets LibTorch's intra-op threads (it starts with one here); 0 uses every hardware thread. */
void SetNumberOfThreads(int threads);

/** Inference with a trained model on raw 2-D images: robust intensity normalisation, padding to the network's
 *  grid, no autograd. Images are (H, W) float tensors in any intensity range; flows are (2, H, W), x then y, in
 *  pixels, with fixed(x) ~ moving(x + u(x)). Works for any size from MinimumSize upward; the grid the network sees
 *  (the scale and the padding) is the NetworkGrid's. */
class FlowEstimator
{
public:
  static constexpr int64_t MinimumSize = NetworkGrid::MinimumSize;

  explicit FlowEstimator(Model model, torch::Device device = torch::kCPU);

  /** Refinement iterations (0 = the model's default). */
  void SetIterations(int iterations) { m_Iterations = iterations; }
  /** Work whose correlation (the all-pairs volume, or the on-demand scratch) would exceed this many bytes is
   *  refused with a clear error. */
  void SetMemoryBudget(double bytes) { m_MemoryBudget = bytes; }
  /** How the network computes its correlation (RAFTImpl::SetCorrelationMode; Auto by default). The on-demand
   *  mode needs memory linear in the frame size, which lets large frames pass the memory budget. */
  void SetCorrelationMode(CorrelationMode mode) { m_Model.network->SetCorrelationMode(mode); }
  CorrelationMode GetCorrelationMode() const { return m_Model.network->GetCorrelationMode(); }
  /** Subtract the network's answer for the reference registered to itself (its zero-motion response) from every
   *  estimate. A trained network is not exactly equivariant: on ultrasound it reports a steady sub-pixel shift for
   *  a still pair, which would otherwise bias every frame and add up along warm-started sequences. Costs one extra
   *  refinement per reference and iteration count. On by default. */
  void SetZeroMotionCalibration(bool calibrate) { m_ZeroMotionCalibration = calibrate; }
  bool GetZeroMotionCalibration() const { return m_ZeroMotionCalibration; }
  /** The network sees the images resampled by this factor (0 < scale <= MaximumScale; 1 by default), never below
   *  MinimumSize, and its field is interpolated back onto the images' grid. The network's work grows with the
   *  square of the scale; below 1, the detail it cannot see is for a full-resolution refinement (uraft::RefineFlow);
   *  above 1, its 1/8-resolution grid is finer than an eighth of the pixels. */
  void SetNetworkScale(double scale);
  double GetNetworkScale() const { return m_NetworkScale; }
  static constexpr double MaximumScale = 4.0;
  /** Residual passes after each estimate (0 by default): the moving image is warped by the field so far and the
   *  network registers what is left, seeing the images at the residual scale, and each residual is composed with
   *  the field. One pass on the 1/8-resolution grid under-estimates small motions and misses fine detail; a pass on
   *  the nearly aligned pair, on a finer grid, recovers much of both (a recursive cascade of one network). Each pass
   *  costs one estimate at the residual scale, without a warm start. */
  void SetResidualPasses(int passes);
  int GetResidualPasses() const { return m_ResidualPasses; }
  /** The network scale of the residual passes: the nearly aligned pair is seen at twice its resolution. */
  static constexpr double ResidualScale = 2.0;
  /** Iterations of the model's fine update (FineUpdateBlock) after each estimate, at the images' own resolution;
   *  negative (the default): the model's own count; 0 skips it. Nothing for a model without one. */
  void SetFineUpdateIterations(int iterations) { m_FineUpdateIterations = iterations; }
  /** The iterations an estimate runs: 0 when the model has no fine update. */
  int FineUpdateIterations() const;
  /** See InferencePrecision; BFloat16 needs the CPU device. Auto by default. */
  void SetPrecision(InferencePrecision precision);
  InferencePrecision GetPrecision() const { return m_Precision; }
  /** Whether estimates run in bfloat16 (the resolved precision). */
  bool UsesBFloat16() const;
  /** Bytes of correlation memory a frame of this size (before padding) needs in the current mode (the larger of
   *  the first and the residual passes'). */
  double CorrelationMemoryBytes(int64_t height, int64_t width) const;

  /** Registers moving to fixed; the fixed image's encoding is reused while the same fixed image comes again. */
  torch::Tensor Estimate(const torch::Tensor & fixed, const torch::Tensor & moving, const torch::Tensor & initialFlow = {});

  /** For sequences: encodes the reference once; EstimateToReference then only encodes each moving frame. */
  void SetReference(const torch::Tensor & fixed);
  torch::Tensor EstimateToReference(const torch::Tensor & moving, const torch::Tensor & initialFlow = {});

  const Model & GetModel() const { return m_Model; }
  torch::Device Device() const { return m_Device; }
  /** Iterations the last estimate ran. */
  int LastIterations() const { return m_LastIterations; }

private:
  /** The image normalised and on the grid, on the device. */
  torch::Tensor Prepare(const torch::Tensor & image, const NetworkGrid & grid) const;
  /** An initial flow of the reference's size on the reference's grid, on the device. */
  torch::Tensor PrepareFlow(const torch::Tensor & flow) const;
  /** One estimate by the network, without the residual passes. */
  torch::Tensor EstimateOnce(const torch::Tensor & moving, const torch::Tensor & initialFlow);
  /** The estimator of the residual passes: this one's model and settings at the residual scale. */
  FlowEstimator & ResidualEstimator();
  /** Correlation bytes on a padded network grid of this size. */
  double NetworkGridMemoryBytes(int64_t height, int64_t width) const;
  /** Refuses work on a network grid of this size over the memory budget. */
  void CheckMemory(int64_t height, int64_t width) const;
  int EffectiveIterations() const { return m_Iterations > 0 ? m_Iterations : m_Model.metadata.iterations; }

  Model m_Model;
  torch::Device m_Device;
  int m_Iterations = 0;
  double m_MemoryBudget = 4.0e9;
  int m_LastIterations = 0;
  FixedImageEncoding m_Reference;
  NetworkGrid m_ReferenceGrid;
  torch::Tensor m_ReferenceImage; ///< the encoded reference as given (float), to recognise it again
  InferencePrecision m_Precision = InferencePrecision::Auto;
  double m_NetworkScale = 1.0;
  int m_ResidualPasses = 0;
  int m_FineUpdateIterations = -1;
  torch::Tensor m_FineReference; ///< the reference normalised at its own resolution and prepared for the fine update
  std::unique_ptr<FlowEstimator> m_ResidualEstimator; ///< created on first use; caches its own reference encoding
  bool m_ZeroMotionCalibration = true;
  torch::Tensor m_ZeroMotionResponse; ///< padded flow of the reference to itself, for the settings below
  int m_ZeroMotionIterations = 0;
};

} // namespace uraft

#endif

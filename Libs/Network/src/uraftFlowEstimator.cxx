#include "uraftFlowEstimator.h"

#include "uraftCorrelationPyramid.h"
#include "uraftSpatialTransformer.h"

#include <ATen/autocast_mode.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace uraft
{

namespace
{

/** CPU autocast to bfloat16 for the scope's lifetime, restoring the thread's previous autocast state after. */
class BFloat16Scope
{
public:
  explicit BFloat16Scope(bool enable)
    : m_Enabled(enable)
  {
    if (m_Enabled)
    {
      m_WasEnabled = at::autocast::is_cpu_enabled();
      m_PreviousType = at::autocast::get_autocast_cpu_dtype();
      at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
      at::autocast::set_cpu_enabled(true);
    }
  }
  ~BFloat16Scope()
  {
    if (m_Enabled)
    {
      at::autocast::set_cpu_enabled(m_WasEnabled);
      at::autocast::set_autocast_cpu_dtype(m_PreviousType);
      if (!m_WasEnabled)
      {
        at::autocast::clear_cache();
      }
    }
  }
  BFloat16Scope(const BFloat16Scope &) = delete;
  BFloat16Scope & operator=(const BFloat16Scope &) = delete;

private:
  bool m_Enabled;
  bool m_WasEnabled = false;
  at::ScalarType m_PreviousType = at::kBFloat16;
};

/** The encodings in float, whatever precision computed them, so that either precision can refine them. */
FixedImageEncoding
InFloat(FixedImageEncoding encoding)
{
  encoding.features = encoding.features.to(torch::kFloat);
  encoding.hidden = encoding.hidden.to(torch::kFloat);
  encoding.context = encoding.context.to(torch::kFloat);
  return encoding;
}

} // namespace

torch::Device
ParseDevice(const std::string & name)
{
  torch::Device device(torch::kCPU);
  try
  {
    device = torch::Device(name);
  }
  catch (const std::exception &)
  {
    throw std::runtime_error("unknown device '" + name + "' (expected cpu or cuda)");
  }
  if (device.is_cuda() && !torch::cuda::is_available())
  {
    throw std::runtime_error("CUDA is unavailable: this LibTorch build or machine has no CUDA device; use --device cpu");
  }
  return device;
}

void
SetNumberOfThreads(int threads)
{
  const int available = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int requested = threads > 0 ? threads : available;
  // Setting the count, even to its current value, discards LibTorch's thread state and doubled a frame's time.
  if (requested != at::get_num_threads())
  {
    at::set_num_threads(requested);
  }
}

FlowEstimator::FlowEstimator(Model model, torch::Device device)
  : m_Model(std::move(model))
  , m_Device(device)
{
  // Only what is needed: the modules may be shared with estimators computing in other threads.
  const auto prepare = [this](torch::nn::Module & module) {
    const auto parameters = module.parameters();
    if (std::any_of(parameters.begin(), parameters.end(), [this](const torch::Tensor & p) { return p.device() != m_Device; }))
    {
      module.to(m_Device);
    }
    if (module.is_training())
    {
      module.eval();
    }
  };
  prepare(*m_Model.network);
  if (m_Model.fineUpdate)
  {
    prepare(*m_Model.fineUpdate);
  }
}

void
FlowEstimator::SetPrecision(InferencePrecision precision)
{
  if (precision == InferencePrecision::BFloat16 && !m_Device.is_cpu())
  {
    throw std::runtime_error("bfloat16 inference is implemented for the CPU only; use float32 on " + m_Device.str());
  }
  if (precision != m_Precision)
  {
    m_Precision = precision;
    if (m_ReferenceImage.defined())
    {
      SetReference(m_ReferenceImage); // its encoding and calibration in the new precision
    }
  }
}

namespace
{
void
CheckScale(double scale, const std::string & what)
{
  if (!(scale > 0.0 && scale <= FlowEstimator::MaximumScale))
  {
    throw std::runtime_error("the " + what + " must lie in (0, " +
                             std::to_string(static_cast<int>(FlowEstimator::MaximumScale)) + "], not " +
                             std::to_string(scale));
  }
}

} // namespace

void
FlowEstimator::SetNetworkScale(double scale)
{
  CheckScale(scale, "network scale");
  if (scale != m_NetworkScale)
  {
    m_NetworkScale = scale;
    if (m_ReferenceImage.defined())
    {
      SetReference(m_ReferenceImage); // encoded and calibrated at the new scale
    }
  }
}

void
FlowEstimator::SetResidualPasses(int passes)
{
  if (passes < 0)
  {
    throw std::runtime_error("the number of residual passes cannot be negative (" + std::to_string(passes) + ")");
  }
  m_ResidualPasses = passes;
}

FlowEstimator &
FlowEstimator::ResidualEstimator()
{
  if (!m_ResidualEstimator)
  {
    m_ResidualEstimator = std::make_unique<FlowEstimator>(m_Model, m_Device); // shares this one's network
  }
  auto & residual = *m_ResidualEstimator;
  residual.SetIterations(m_Iterations);
  residual.SetMemoryBudget(m_MemoryBudget);
  residual.SetZeroMotionCalibration(m_ZeroMotionCalibration);
  residual.SetPrecision(m_Precision);
  residual.SetNetworkScale(ResidualScale);
  residual.SetFineUpdateIterations(m_FineUpdateIterations);
  return residual;
}

bool
FlowEstimator::UsesBFloat16() const
{
  if (m_Precision == InferencePrecision::Auto)
  {
    return m_Device.is_cpu() && CPUHasNativeBFloat16();
  }
  return m_Precision == InferencePrecision::BFloat16;
}

double
FlowEstimator::CorrelationMemoryBytes(int64_t height, int64_t width) const
{
  const auto size = NetworkGrid(height, width, m_NetworkScale).PaddedSize();
  const double bytes = NetworkGridMemoryBytes(size[0], size[1]);
  if (m_ResidualPasses > 0)
  {
    const auto residual = NetworkGrid(height, width, ResidualScale).PaddedSize();
    return std::max(bytes, NetworkGridMemoryBytes(residual[0], residual[1]));
  }
  return bytes;
}

double
FlowEstimator::NetworkGridMemoryBytes(int64_t height, int64_t width) const
{
  const auto featureHeight = height / 8;
  const auto featureWidth = width / 8;
  const auto & configuration = m_Model.network->Configuration();
  if (UsesOnDemandCorrelation(GetCorrelationMode(), featureHeight, featureWidth, EffectiveIterations()))
  {
    return OnDemandCorrelation::MemoryBytes(1,
                                            featureHeight,
                                            featureWidth,
                                            configuration.featureDimension,
                                            configuration.correlationLevels,
                                            configuration.correlationRadius);
  }
  return CorrelationPyramid::MemoryBytes(1, featureHeight, featureWidth, configuration.correlationLevels);
}

void
FlowEstimator::CheckMemory(int64_t height, int64_t width) const
{
  const auto bytes = NetworkGridMemoryBytes(height, width);
  if (bytes > m_MemoryBudget)
  {
    const bool onDemand = UsesOnDemandCorrelation(GetCorrelationMode(), height / 8, width / 8, EffectiveIterations());
    throw std::runtime_error("a " + std::to_string(width) + "x" + std::to_string(height) + " frame needs " +
                             std::to_string(static_cast<int64_t>(bytes / 1e6)) + " MB of " +
                             (onDemand ? "on-demand correlation" : "correlation volume") +
                             ", over the memory budget of " +
                             std::to_string(static_cast<int64_t>(m_MemoryBudget / 1e6)) + " MB; downsample the frames" +
                             (onDemand ? "" : " or compute the correlation on demand"));
  }
}

torch::Tensor
FlowEstimator::Prepare(const torch::Tensor & image, const NetworkGrid & grid) const
{
  const auto size = grid.PaddedSize();
  CheckMemory(size[0], size[1]);
  // Normalised before padding, so that the replicated border does not weigh in the percentiles.
  const auto batch = grid.Resample(image.to(torch::kFloat).unsqueeze(0).unsqueeze(0));
  return grid.Pad(NormalizeIntensity(batch, m_Model.metadata.normalization)).to(m_Device);
}

torch::Tensor
FlowEstimator::PrepareFlow(const torch::Tensor & flow) const
{
  if (!flow.defined())
  {
    return {};
  }
  const auto size = m_ReferenceGrid.ImageSize();
  if (flow.dim() != 3 || flow.size(0) != 2 || flow.size(1) != size[0] || flow.size(2) != size[1])
  {
    throw std::runtime_error("the initial flow must be (2, H, W) with the fixed image's size");
  }
  return m_ReferenceGrid.FlowsToNetwork(flow.to(torch::kFloat).unsqueeze(0)).to(m_Device);
}

torch::Tensor
FlowEstimator::Estimate(const torch::Tensor & fixed, const torch::Tensor & moving, const torch::Tensor & initialFlow)
{
  // Sequences register every frame to one reference through per-frame filters: encode it only when it changes.
  const auto fixedFloat = fixed.to(torch::kFloat);
  const bool sameReference = m_ReferenceImage.defined() && m_ReferenceImage.sizes() == fixedFloat.sizes() &&
                             torch::equal(m_ReferenceImage, fixedFloat);
  if (!sameReference)
  {
    SetReference(fixedFloat);
  }
  return EstimateToReference(moving, initialFlow);
}

void
FlowEstimator::SetReference(const torch::Tensor & fixed)
{
  TORCH_CHECK(fixed.dim() == 2, "expected a 2-D image tensor");
  torch::InferenceMode inference;
  const NetworkGrid grid(fixed.size(0), fixed.size(1), m_NetworkScale);
  const auto batch = Prepare(fixed, grid);
  {
    BFloat16Scope precision(UsesBFloat16());
    m_Reference = InFloat(m_Model.network->EncodeFixed(batch));
  }
  m_ReferenceGrid = grid;
  m_ReferenceImage = fixed.to(torch::kFloat, /*non_blocking=*/false, /*copy=*/true);
  m_FineReference = torch::Tensor();
  m_ZeroMotionResponse = torch::Tensor();
}

torch::Tensor
FlowEstimator::EstimateToReference(const torch::Tensor & moving, const torch::Tensor & initialFlow)
{
  TORCH_CHECK(m_Reference.features.defined(), "no reference image set");
  const auto size = m_ReferenceGrid.ImageSize();
  if (moving.dim() != 2 || moving.size(0) != size[0] || moving.size(1) != size[1])
  {
    throw std::runtime_error("the moving image must have the size of the fixed image");
  }
  auto flow = EstimateOnce(moving, initialFlow);
  if (m_ResidualPasses > 0)
  {
    torch::InferenceMode inference;
    auto & residualEstimator = ResidualEstimator();
    const auto movingBatch = moving.to(torch::kFloat).unsqueeze(0).unsqueeze(0);
    for (int pass = 0; pass < m_ResidualPasses; ++pass)
    {
      // fixed(x) ~ warped(x + r(x)) = moving(x + r(x) + u(x + r(x))): the composed field is r + u o (id + r).
      // A zero field leaves the moving image as it is (resampling would perturb it by rounding), so that a still
      // pair stays exactly still.
      const auto warped = flow.any().item<bool>() ? WarpImage(movingBatch, flow.unsqueeze(0)).squeeze(0).squeeze(0)
                                                  : movingBatch[0][0];
      const auto residual = residualEstimator.Estimate(m_ReferenceImage, warped);
      flow = (residual + WarpImage(flow.unsqueeze(0), residual.unsqueeze(0)).squeeze(0)).contiguous();
    }
  }
  return flow;
}

torch::Tensor
FlowEstimator::EstimateOnce(const torch::Tensor & moving, const torch::Tensor & initialFlow)
{
  torch::InferenceMode inference;
  const auto movingBatch = Prepare(moving, m_ReferenceGrid);
  BFloat16Scope precision(UsesBFloat16());
  auto movingFeatures = m_Model.network->EncodeMoving(movingBatch).to(torch::kFloat);
  const int iterations = EffectiveIterations();
  auto prediction = m_Model.network->Refine(
    m_Reference, movingFeatures, iterations, PrepareFlow(initialFlow), /*keepAllIterations=*/false);
  m_LastIterations = prediction.iterationsRun;
  auto padded = prediction.flows.back().to(torch::kFloat);
  if (m_ZeroMotionCalibration)
  {
    if (!m_ZeroMotionResponse.defined() || m_ZeroMotionIterations != iterations)
    {
      // The fixed features double as the moving features of the still pair (one encoder encodes both).
      m_ZeroMotionResponse =
        m_Model.network->Refine(m_Reference, m_Reference.features, iterations, {}, false)
          .flows.back()
          .to(torch::kFloat);
      m_ZeroMotionIterations = iterations;
    }
    padded = padded - m_ZeroMotionResponse;
  }
  auto flow = m_ReferenceGrid.FlowsFromNetwork(padded);
  if (const int fineIterations = FineUpdateIterations(); fineIterations > 0)
  {
    const auto normalised = [this](const torch::Tensor & image) {
      return NormalizeIntensity(image.to(torch::kFloat).unsqueeze(0).unsqueeze(0), m_Model.metadata.normalization)
        .to(m_Device);
    };
    if (!m_FineReference.defined())
    {
      m_FineReference = FineUpdateBlockImpl::PrepareImages(normalised(m_ReferenceImage));
    }
    flow = m_Model.fineUpdate->Update(m_FineReference, FineUpdateBlockImpl::PrepareImages(normalised(moving)), flow,
                                      fineIterations)
             .back();
  }
  return flow.squeeze(0).to(torch::kCPU).contiguous();
}

int
FlowEstimator::FineUpdateIterations() const
{
  if (!m_Model.fineUpdate)
  {
    return 0;
  }
  return m_FineUpdateIterations < 0 ? m_Model.metadata.fineUpdateIterations : m_FineUpdateIterations;
}

} // namespace uraft

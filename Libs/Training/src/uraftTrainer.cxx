#include "uraftTrainer.h"

#include "uraftFeatureMatchingLoss.h"
#include "uraftImagePreprocessing.h"
#include "uraftSpatialTransformer.h"

#include <torch/serialize.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

namespace uraft
{
namespace
{

torch::Tensor
Normalize(const torch::Tensor & images, const Model & model)
{
  return NormalizeIntensity(images, model.metadata.normalization);
}

const char * const LogHeader = "step,loss,similarity,smoothness,learning_rate,validation_epe,seconds,feature_matching,warp_flow_error";

/** Drops the log lines of steps after `lastStep`: a run stopped after its last checkpoint repeats them. */
void
TruncateLog(const std::filesystem::path & log, int64_t lastStep)
{
  std::ifstream in(log);
  std::vector<std::string> kept;
  for (std::string line; std::getline(in, line);)
  {
    if (kept.empty() || std::stoll(line.substr(0, line.find(','))) <= lastStep)
    {
      kept.push_back(line);
    }
  }
  in.close();
  std::ofstream out(log, std::ios::trunc);
  for (const auto & line : kept)
  {
    out << line << '\n';
  }
}

/** RAFT's supervised sequence loss: mean |u_i - u| over the iterations with weights gamma^(N-1-i). */
torch::Tensor
SequenceFlowError(const std::vector<torch::Tensor> & flows, const torch::Tensor & trueFlow, double gamma)
{
  return IterationWeightedMean(
    static_cast<int>(flows.size()), gamma, [&](int i) { return (flows[i] - trueFlow).abs().mean(); });
}

} // namespace

double
OneCycleLearningRate(int64_t step, int64_t steps, double peak, double warmupFraction)
{
  const double initial = peak / 25.0;
  const double final = initial / 1.0e4;
  const double warmup = std::max(1.0, warmupFraction * static_cast<double>(steps));
  const double t = static_cast<double>(step);
  if (t < warmup)
  {
    return initial + (peak - initial) * t / warmup;
  }
  const double remaining = std::max(1.0, static_cast<double>(steps) - warmup);
  return peak + (final - peak) * std::min(1.0, (t - warmup) / remaining);
}

double
EndPointError(RAFT & model, const std::vector<TrainingSample> & samples, int iterations)
{
  if (samples.empty())
  {
    return -1.0;
  }
  const bool training = model->is_training();
  const auto device = model->parameters().front().device();
  model->eval();
  double sum = 0.0;
  int64_t count = 0;
  {
    torch::NoGradGuard noGrad;
    for (const auto & sample : samples)
    {
      TORCH_CHECK(sample.trueFlow.defined(), "validation samples need a true flow");
      auto fixed = NormalizeIntensity(sample.fixed.to(device));
      auto moving = NormalizeIntensity(sample.moving.to(device));
      auto prediction = model->forward(fixed, moving, iterations, {}, false);
      auto error = (prediction.flows.back() - sample.trueFlow.to(device)).pow(2).sum(1).sqrt();
      sum += error.sum().item<double>();
      count += error.numel();
    }
  }
  model->train(training);
  return sum / static_cast<double>(count);
}

Trainer::Trainer(Model model, TrainingOptions options, SampleSource source, std::vector<TrainingSample> validation)
  : m_Model(std::move(model))
  , m_Options(std::move(options))
  , m_Source(std::move(source))
  , m_Validation(std::move(validation))
  , m_Random(m_Options.seed)
{
  torch::manual_seed(m_Options.seed);
  m_Model.network->to(m_Options.device);
  m_Optimizer = std::make_unique<torch::optim::AdamW>(
    m_Model.network->parameters(),
    torch::optim::AdamWOptions(m_Options.learningRate).weight_decay(m_Options.weightDecay).eps(1e-8));
}

Trainer::~Trainer() = default;

void
Trainer::SetCommunicator(std::shared_ptr<ProcessGroupCommunicator> communicator)
{
  m_Communicator = std::move(communicator);
  if (m_Communicator)
  {
    m_Random.seed(RankSeed(m_Options.seed, m_Communicator->Rank()));
    ShareLeaderState();
  }
}

bool
Trainer::Resume()
{
  const auto directory = m_Options.checkpointDirectory;
  bool found = false;
  if (IsLeader() && !directory.empty() && std::filesystem::exists(directory / "state.txt"))
  {
    auto loaded = LoadModel(directory / "model.pt");
    if (loaded.metadata.variant != m_Model.metadata.variant)
    {
      throw std::runtime_error("checkpoint in " + directory.string() + " holds a " +
                               ToString(loaded.metadata.variant) + " model, not " + ToString(m_Model.metadata.variant));
    }
    CopyWeights(loaded, m_Model);
    torch::load(*m_Optimizer, (directory / "optimizer.pt").string(), m_Options.device);
    std::ifstream state(directory / "state.txt");
    state >> m_Step >> m_Random;
    if (!state)
    {
      throw std::runtime_error("corrupt training state in " + (directory / "state.txt").string());
    }
    found = true;
  }
  if (m_Communicator)
  {
    auto flag = torch::tensor({ found ? int64_t{ 1 } : int64_t{ 0 } }, torch::kLong);
    m_Communicator->Broadcast({ flag });
    found = flag.item<int64_t>() != 0;
    if (found)
    {
      ShareLeaderState();
      if (!IsLeader())
      {
        m_Random.seed(RankSeed(m_Options.seed, m_Communicator->Rank()) + static_cast<std::uint64_t>(m_Step));
      }
    }
  }
  if (found)
  {
    torch::manual_seed(m_Options.seed + static_cast<uint64_t>(m_Step));
  }
  return found;
}

void
Trainer::ShareLeaderState()
{
  auto parameters = m_Model.network->parameters();
  auto buffers = m_Model.network->buffers();
  parameters.insert(parameters.end(), buffers.begin(), buffers.end());
  m_Communicator->Broadcast(parameters);
  // The optimiser's state as rank 0 serialises it: its moments exist only after a first step.
  std::string bytes;
  if (IsLeader())
  {
    std::ostringstream stream;
    torch::serialize::OutputArchive archive;
    m_Optimizer->save(archive);
    archive.save_to(stream);
    bytes = stream.str();
  }
  auto header = torch::tensor({ m_Step, static_cast<int64_t>(bytes.size()) }, torch::kLong);
  m_Communicator->Broadcast({ header });
  m_Step = header[0].item<int64_t>();
  auto payload = torch::zeros({ header[1].item<int64_t>() }, torch::kUInt8);
  if (IsLeader())
  {
    std::memcpy(payload.data_ptr<uint8_t>(), bytes.data(), bytes.size());
  }
  m_Communicator->Broadcast({ payload });
  if (!IsLeader() && payload.numel() > 0)
  {
    std::istringstream stream(std::string(reinterpret_cast<const char *>(payload.data_ptr<uint8_t>()),
                                          static_cast<std::size_t>(payload.numel())));
    torch::serialize::InputArchive archive;
    archive.load_from(stream, m_Options.device);
    m_Optimizer->load(archive);
  }
}

void
Trainer::SaveCheckpoint() const
{
  const auto directory = m_Options.checkpointDirectory;
  std::filesystem::create_directories(directory);
  Model snapshot = m_Model;
  snapshot.metadata.trainingSteps = m_Step;
  snapshot.metadata.weightStorage = WeightStorage::Float32; // resumed exactly, whatever the initial model's file held
  SaveModel(snapshot, directory / "model.pt");
  torch::save(*m_Optimizer, (directory / "optimizer.pt.partial").string());
  std::filesystem::rename(directory / "optimizer.pt.partial", directory / "optimizer.pt");
  {
    std::ofstream state(directory / "state.txt.partial");
    state << m_Step << '\n' << m_Random << '\n';
  }
  std::filesystem::rename(directory / "state.txt.partial", directory / "state.txt");
}

LossValue
Trainer::Step(const TrainingSample & raw)
{
  m_Model.network->train();
  const auto sample = Augment(raw, m_Random, m_Options.augmentation);
  const auto fixed = Normalize(sample.fixed.to(m_Options.device), m_Model);
  const auto moving = Normalize(sample.moving.to(m_Options.device), m_Model);

  auto forward =
    m_Model.network(fixed, moving, m_Options.iterations, PerturbedStart(m_Options.perturbedStartFraction, fixed));
  auto value = DirectionalLoss(forward.flows, fixed, moving, m_Options.loss);
  if (m_Options.loss.cyclic)
  {
    // U-RAFT's cycle: I_f' = STN(u_fm, I_m) must map back onto I_m through the flow estimated for (I_m, I_f').
    auto fixedPrime = WarpImage(moving, forward.flows.back());
    auto backward = m_Model.network(moving, fixedPrime, m_Options.iterations);
    auto cycle = DirectionalLoss(backward.flows, moving, fixedPrime, m_Options.loss);
    value.total = 0.5 * (value.total + cycle.total);
  }
  if (m_Options.knownFlowWeight > 0.0 && sample.trueFlow.defined())
  {
    const auto error = SequenceFlowError(forward.flows, sample.trueFlow.to(m_Options.device), m_Options.loss.gamma);
    value.warpFlowError = error.item<double>();
    value.total = value.total + m_Options.knownFlowWeight * error;
  }
  if (m_Options.experimental.featureMatchingWeight > 0.0 || m_Options.warpFlowWeight > 0.0)
  {
    AddWarpPairTerms(raw.fixed, value);
  }

  for (auto & group : m_Optimizer->param_groups())
  {
    static_cast<torch::optim::AdamWOptions &>(group.options())
      .lr(OneCycleLearningRate(m_Step, m_Options.steps, m_Options.learningRate, m_Options.warmupFraction));
  }
  m_Optimizer->zero_grad();
  value.total.backward();
  if (m_Communicator)
  {
    m_Communicator->AverageGradients(m_Model.network->parameters());
  }
  torch::nn::utils::clip_grad_norm_(m_Model.network->parameters(), m_Options.gradientClip);
  m_Optimizer->step();
  ++m_Step;
  return value;
}

torch::Tensor
RandomSmoothFlow(int64_t batch, int64_t height, int64_t width, double amplitude, std::mt19937_64 & random)
{
  // Uniform values on a 3 x 3 lattice, bilinearly interpolated: smooth like tissue motion, bounded by amplitude.
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<float> lattice(static_cast<size_t>(batch * 2 * 9));
  for (auto & value : lattice)
  {
    value = static_cast<float>(amplitude * (2.0 * unit(random) - 1.0));
  }
  const auto coarse = torch::from_blob(lattice.data(), { batch, 2, 3, 3 }, torch::kFloat);
  return torch::nn::functional::interpolate(coarse,
                                            torch::nn::functional::InterpolateFuncOptions()
                                              .size(std::vector<int64_t>{ height, width })
                                              .mode(torch::kBilinear)
                                              .align_corners(true));
}

torch::Tensor
Trainer::PerturbedStart(double fraction, const torch::Tensor & like)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (fraction <= 0.0 || unit(m_Random) >= fraction)
  {
    return {};
  }
  const double amplitude = m_Options.perturbedStartAmplitude * unit(m_Random);
  return RandomSmoothFlow(like.size(0), like.size(2), like.size(3), amplitude, m_Random).to(like.options());
}

torch::Tensor
Trainer::WarpPairFlow(const torch::Tensor & images)
{
  const int64_t batch = images.size(0);
  const double smallest = m_Options.warpPairMinimumAmplitude;
  if (smallest <= 0.0 || smallest >= m_Options.warpPairAmplitude)
  {
    return RandomSmoothFlow(batch, images.size(2), images.size(3), m_Options.warpPairAmplitude, m_Random)
      .to(images.options());
  }
  // One amplitude per pair, log-uniform: every scale of motion is equally frequent.
  std::uniform_real_distribution<double> logAmplitude(std::log(smallest), std::log(m_Options.warpPairAmplitude));
  std::vector<float> amplitudes(static_cast<size_t>(batch));
  for (auto & amplitude : amplitudes)
  {
    amplitude = static_cast<float>(std::exp(logAmplitude(m_Random)));
  }
  const auto scale = torch::from_blob(amplitudes.data(), { batch, 1, 1, 1 }, torch::kFloat).clone();
  return (RandomSmoothFlow(batch, images.size(2), images.size(3), 1.0, m_Random) * scale).to(images.options());
}

void
Trainer::AddWarpPairTerms(const torch::Tensor & images, LossValue & value)
{
  // images(x + u(x)) is the fixed image of a pair whose moving image is `images`, with the known flow u.
  const auto flow = WarpPairFlow(images);
  AugmentationOptions augmentation = m_Options.augmentation;
  augmentation.speckleStandardDeviation = m_Options.warpPairSpeckle;
  auto pair = Augment(TrainingSample{ WarpImage(images, flow), images, flow }, m_Random, augmentation);
  pair.trueFlow = pair.trueFlow.to(m_Options.device);
  const auto fixed = Normalize(pair.fixed.to(m_Options.device), m_Model);
  const auto movingFeatures = m_Model.network->EncodeMoving(Normalize(pair.moving.to(m_Options.device), m_Model));

  const bool flowTerm = m_Options.warpFlowWeight > 0.0;
  // The context network is only needed for a flow.
  const FixedImageEncoding encoding =
    flowTerm ? m_Model.network->EncodeFixed(fixed) : FixedImageEncoding{ m_Model.network->EncodeMoving(fixed), {}, {} };
  const auto matching = FeatureMatchingLoss(encoding.features, movingFeatures, pair.trueFlow);
  value.featureMatching = matching.item<double>();
  value.total = value.total + m_Options.experimental.featureMatchingWeight * matching;
  if (flowTerm)
  {
    // A warm start: the known warp with a random smooth error, as the previous frame's field is.
    auto start = PerturbedStart(m_Options.warpPairWarmStartFraction, pair.trueFlow);
    if (start.defined())
    {
      start = start + pair.trueFlow;
    }
    const auto prediction = m_Model.network->Refine(encoding, movingFeatures, m_Options.iterations, start, true);
    const auto error = SequenceFlowError(prediction.flows, pair.trueFlow, m_Options.loss.gamma);
    value.warpFlowError = error.item<double>();
    value.total = value.total + m_Options.warpFlowWeight * error;
  }
}

double
Trainer::Validate()
{
  return EndPointError(m_Model.network, m_Validation, m_Options.validationIterations);
}

void
Trainer::Run(const std::function<void(const TrainingProgress &)> & onStep)
{
  if (!m_Options.logFile.empty() && IsLeader())
  {
    if (m_Options.logFile.has_parent_path())
    {
      std::filesystem::create_directories(m_Options.logFile.parent_path());
    }
    const bool fresh = m_Step == 0 || !std::filesystem::exists(m_Options.logFile);
    if (!fresh)
    {
      TruncateLog(m_Options.logFile, m_Step);
    }
    m_Log.open(m_Options.logFile, fresh ? std::ios::trunc : std::ios::app);
    if (!m_Log)
    {
      throw std::runtime_error("cannot write training log " + m_Options.logFile.string());
    }
    if (fresh)
    {
      m_Log << LogHeader << '\n';
    }
  }
  const auto start = std::chrono::steady_clock::now();
  while (m_Step < m_Options.steps)
  {
    const double learningRate = OneCycleLearningRate(m_Step, m_Options.steps, m_Options.learningRate, m_Options.warmupFraction);
    const auto value = Step(m_Source(m_Random));
    if (!std::isfinite(value.total.item<double>()))
    {
      throw std::runtime_error("training diverged at step " + std::to_string(m_Step) + " (non-finite loss)");
    }
    TrainingProgress progress;
    progress.step = m_Step;
    progress.loss = value.total.item<double>();
    progress.similarity = value.similarity;
    progress.smoothness = value.smoothness;
    progress.featureMatching = value.featureMatching;
    progress.warpFlowError = value.warpFlowError;
    progress.learningRate = learningRate;
    const bool last = m_Step == m_Options.steps;
    if (IsLeader() && m_Options.validationInterval > 0 && (m_Step % m_Options.validationInterval == 0 || last))
    {
      progress.validationEPE = Validate();
    }
    progress.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (m_Log)
    {
      m_Log << progress.step << ',' << progress.loss << ',' << progress.similarity << ',' << progress.smoothness << ','
            << progress.learningRate << ',';
      if (progress.validationEPE >= 0.0)
      {
        m_Log << progress.validationEPE;
      }
      m_Log << ',' << progress.seconds << ',' << progress.featureMatching << ',' << progress.warpFlowError << '\n';
      m_Log.flush();
    }
    if (IsLeader() && !m_Options.checkpointDirectory.empty() && m_Options.checkpointInterval > 0 &&
        (m_Step % m_Options.checkpointInterval == 0 || last))
    {
      SaveCheckpoint();
    }
    if (onStep)
    {
      onStep(progress);
    }
  }
  m_Model.metadata.trainingSteps = m_Step;
}

} // namespace uraft

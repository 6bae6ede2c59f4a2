#include "uraftConfidenceNetwork.h"

#include "uraftAtomicOutput.h"
#include "uraftSpatialTransformer.h"

#include <torch/serialize.h>

#include <algorithm>
#include <stdexcept>

namespace uraft
{
namespace
{

constexpr const char * FormatKey = "uraft.format";
constexpr const char * FormatName = "U-RAFT confidence model";
constexpr int64_t FormatVersion = 4; // 2: the coarse path; 3: the field's roughness; 4: the echoes' distance
constexpr int64_t CoarseFactor = 8;
constexpr int64_t Width = 24;

torch::Tensor
Standardised(const torch::Tensor & images)
{
  const auto mean = images.mean({ 1, 2, 3 }, true);
  const auto deviation = images.std({ 1, 2, 3 }, false, true);
  return (images - mean) / (deviation + 1e-6);
}

/** Gaussian blur of (N, C, H, W), each channel alone, sigma in pixels, the borders replicated. */
torch::Tensor
Blurred(const torch::Tensor & images, double sigma)
{
  const auto radius = static_cast<int64_t>(3.0 * sigma);
  const auto offsets = torch::arange(-radius, radius + 1, images.options());
  auto kernel = torch::exp(-offsets.pow(2) / (2.0 * sigma * sigma));
  kernel = kernel / kernel.sum();
  namespace F = torch::nn::functional;
  const auto channels = images.size(1);
  const auto padded = F::pad(images, F::PadFuncOptions({ radius, radius, radius, radius }).mode(torch::kReplicate));
  const auto rows = F::conv2d(padded, kernel.view({ 1, 1, 1, -1 }).expand({ channels, 1, 1, 2 * radius + 1 }),
                              F::Conv2dFuncOptions().groups(channels));
  return F::conv2d(rows, kernel.view({ 1, 1, -1, 1 }).expand({ channels, 1, 2 * radius + 1, 1 }),
                   F::Conv2dFuncOptions().groups(channels));
}

/** Variance of a standardised image in a Gaussian window of 3 pixels. */
torch::Tensor
LocalVariance(const torch::Tensor & standardised)
{
  const auto mean = Blurred(standardised, 3.0);
  return (Blurred(standardised * standardised, 3.0) - mean * mean).clamp_min(0.0);
}

/** log of the local variance over the image's median local variance, bounded: how much texture a pixel has for its
 *  image, which a convolution alone cannot tell. */
torch::Tensor
RelativeTexture(const torch::Tensor & variance)
{
  const auto median = std::get<0>(variance.flatten(1).median(1)).view({ -1, 1, 1, 1 });
  return torch::log((variance + 1e-6) / (median + 1e-6)).clamp(-8.0, 4.0);
}

/** Chessboard distance in pixels, in steps of CoarseFactor, from each pixel to the nearest block holding an echo: a
 *  local standard deviation above about 3 % of the image's. Echo-free water or shadow can be wider than any receptive
 *  field, and a field's error there grows with the distance from the echoes it is interpolated from. An image
 *  without an echo is as far as its size. */
torch::Tensor
EchoDistance(const torch::Tensor & variance)
{
  namespace F = torch::nn::functional;
  auto reached = F::max_pool2d((variance > 1e-3).to(torch::kFloat),
                               F::MaxPool2dFuncOptions(CoarseFactor).ceil_mode(true));
  auto steps = torch::zeros_like(reached);
  const auto most = std::max(reached.size(2), reached.size(3));
  for (int64_t step = 0; step < most && reached.min().item<float>() < 0.5f; ++step)
  {
    steps += 1.0 - reached;
    reached = F::max_pool2d(reached, F::MaxPool2dFuncOptions(3).stride(1).padding(1));
  }
  return F::interpolate(static_cast<double>(CoarseFactor) * steps,
                        F::InterpolateFuncOptions()
                          .size(std::vector<int64_t>{ variance.size(2), variance.size(3) })
                          .mode(torch::kBilinear)
                          .align_corners(false));
}

/** |u - G * u|, G a Gaussian of 9 pixels: how far a field departs from its own smooth version, where a smooth
 *  motion was registered with errors. A convolution of |u| alone cannot see it. */
torch::Tensor
Roughness(const torch::Tensor & flow)
{
  return (flow - Blurred(flow, 9.0)).pow(2).sum(1, true).sqrt();
}

std::string
FirstLine(const std::string & text)
{
  return text.substr(0, text.find('\n'));
}

} // namespace

torch::Tensor
ConfidenceEvidence(const torch::Tensor & fixed, const torch::Tensor & moving, const torch::Tensor & forward,
                   const torch::Tensor & backward)
{
  if (fixed.dim() != 4 || fixed.size(1) != 1 || moving.sizes() != fixed.sizes() || forward.dim() != 4 ||
      forward.size(1) != 2 || forward.sizes() != backward.sizes() || forward.size(0) != fixed.size(0) ||
      forward.size(2) != fixed.size(2) || forward.size(3) != fixed.size(3))
  {
    throw std::invalid_argument("confidence evidence needs images (N, 1, H, W) and flows (N, 2, H, W) of one size");
  }
  torch::NoGradGuard noGradient;
  const auto fixedImage = Standardised(fixed.to(torch::kFloat));
  const auto warped = WarpImage(Standardised(moving.to(torch::kFloat)), forward);
  const auto mismatch = forward + WarpImage(backward, forward);
  const auto variance = LocalVariance(fixedImage);
  return torch::cat({ fixedImage, warped, (fixedImage - warped).abs(),
                      torch::log1p(mismatch.pow(2).sum(1, true).sqrt()), InsideFrameMask(forward).to(torch::kFloat),
                      torch::log1p(forward.pow(2).sum(1, true).sqrt()), RelativeTexture(variance),
                      torch::log1p(Roughness(forward.to(torch::kFloat))), torch::log1p(EchoDistance(variance)) },
                    1);
}

ConfidenceNetworkImpl::ConfidenceNetworkImpl()
{
  namespace nn = torch::nn;
  const auto dilated = [](int64_t in, int64_t dilation) {
    return nn::Conv2d(nn::Conv2dOptions(in, Width, 3).padding(dilation).dilation(dilation));
  };
  m_Fine = register_module("fine", nn::Sequential(dilated(ConfidenceEvidenceChannels, 1), nn::ReLU(), dilated(Width, 2),
                                                  nn::ReLU(), dilated(Width, 4), nn::ReLU(), dilated(Width, 8), nn::ReLU()));
  m_Coarse = register_module("coarse", nn::Sequential(dilated(ConfidenceEvidenceChannels, 1), nn::ReLU(),
                                                      dilated(Width, 2), nn::ReLU(), dilated(Width, 4), nn::ReLU()));
  m_Head = register_module("head", nn::Conv2d(nn::Conv2dOptions(2 * Width, 1, 1)));
}

torch::Tensor
ConfidenceNetworkImpl::forward(const torch::Tensor & evidence)
{
  namespace F = torch::nn::functional;
  const std::vector<int64_t> size{ evidence.size(2), evidence.size(3) };
  const auto blocks = F::avg_pool2d(evidence, F::AvgPool2dFuncOptions(CoarseFactor).ceil_mode(true));
  const auto coarse = F::interpolate(m_Coarse->forward(blocks),
                                     F::InterpolateFuncOptions().size(size).mode(torch::kBilinear).align_corners(false));
  // A floor of 0.01 px keeps the likelihood finite where a field is exact.
  return F::softplus(m_Head->forward(torch::cat({ m_Fine->forward(evidence), coarse }, 1))) + 0.01;
}

torch::Tensor
ConfidenceFromExpectedError(const torch::Tensor & expectedError)
{
  return torch::exp(-expectedError);
}

void
SaveConfidenceModel(const ConfidenceModel & model, const std::filesystem::path & path)
{
  torch::serialize::OutputArchive archive;
  archive.write(FormatKey, c10::IValue(std::string(FormatName)));
  archive.write("uraft.format_version", c10::IValue(FormatVersion));
  archive.write("uraft.training_data", c10::IValue(model.trainingData));
  archive.write("uraft.training_steps", c10::IValue(model.trainingSteps));
  ConfidenceNetwork onCPU;
  torch::NoGradGuard noGradient;
  const auto source = model.network->named_parameters();
  for (auto & parameter : onCPU->named_parameters())
  {
    parameter.value().copy_(source[parameter.key()].to(torch::kCPU));
  }
  torch::serialize::OutputArchive weights;
  onCPU->save(weights);
  archive.write("uraft.weights", weights);

  try
  {
    AtomicOutput output(path); // a reader never sees half a file
    archive.save_to(output.TemporaryPath().string());
    output.Commit();
  }
  catch (const std::exception & error)
  {
    throw std::runtime_error("cannot write confidence model " + path.string() + ": " + FirstLine(error.what()));
  }
}

ConfidenceModel
LoadConfidenceModel(const std::filesystem::path & path)
{
  if (!std::filesystem::is_regular_file(path))
  {
    throw std::runtime_error("confidence model file " + path.string() + " does not exist");
  }
  const auto notOne = [&path](const std::string & why) {
    return std::runtime_error(path.string() + " is not a U-RAFT confidence model file (" + why + ")");
  };
  torch::serialize::InputArchive archive;
  try
  {
    archive.load_from(path.string(), torch::Device(torch::kCPU));
  }
  catch (const std::exception &)
  {
    throw notOne("unreadable or truncated archive");
  }
  c10::IValue format, version, data, steps;
  if (!archive.try_read(FormatKey, format) || !format.isString() || format.toStringRef() != FormatName)
  {
    throw notOne("foreign format tag");
  }
  if (!archive.try_read("uraft.format_version", version) || !version.isInt() || version.toInt() != FormatVersion)
  {
    throw notOne("a format version this build does not read");
  }
  ConfidenceModel model;
  if (archive.try_read("uraft.training_data", data) && data.isString())
  {
    model.trainingData = data.toStringRef();
  }
  if (archive.try_read("uraft.training_steps", steps) && steps.isInt())
  {
    model.trainingSteps = steps.toInt();
  }
  model.network = ConfidenceNetwork();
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
    throw notOne("weights do not match: " + FirstLine(error.what()));
  }
  model.network->eval();
  return model;
}

} // namespace uraft

#ifndef uraftConfidenceNetwork_h
#define uraftConfidenceNetwork_h

#include <torch/torch.h>

#include <filesystem>
#include <string>

namespace uraft
{

/** What the confidence network sees of one registration, (N, ConfidenceEvidenceChannels, H, W) on the fixed grid:
 *  the fixed image and the moving image warped by the forward flow (each scaled to zero mean and unit variance, so
 *  that gain does not matter), their absolute difference, log(1 + |d|) of the forward-backward mismatch
 *  d(x) = u_f(x) + u_b(x + u_f(x)), whether x + u_f(x) stays in the image, log(1 + |u_f|), and the fixed image's
 *  texture: the log of its local variance (Gaussian window of 3 pixels) over the image's median one, which a
 *  convolution alone cannot know; log(1 + |u_f - G * u_f|), G a Gaussian of 9 pixels, the field's roughness; and
 *  log(1 + the distance in pixels to the nearest echo), in 8-pixel steps, which no receptive field bounds.
 *  Images (N, 1, H, W); flows (N, 2, H, W) in pixels, fixed(x) ~ moving(x + u_f(x)), u_b of the swapped pair. */
torch::Tensor ConfidenceEvidence(const torch::Tensor & fixed, const torch::Tensor & moving, const torch::Tensor & forward,
                                 const torch::Tensor & backward);
inline constexpr int64_t ConfidenceEvidenceChannels = 9;

/** A learned per-pixel error scale, as SEA-RAFT's (Wang et al. 2024): from the evidence of a registration, the
 *  expected end-point error b(x) > 0 in pixels, the scale of an exponential law of the error, trained by its
 *  negative log-likelihood (uraft::ExpectedErrorLoss) on pairs with a known answer. Two paths, joined by a 1 x 1
 *  convolution: four 3 x 3 convolutions dilated 1, 2, 4 and 8 at full resolution (a receptive field of 31 pixels),
 *  and three dilated 1, 2 and 4 on the evidence averaged over 8 x 8 blocks, upsampled (about 128 pixels), so that a
 *  pixel in an echo-free region sees the echoes around it. About 29 k parameters. */
class ConfidenceNetworkImpl : public torch::nn::Module
{
public:
  ConfidenceNetworkImpl();
  /** (N, ConfidenceEvidenceChannels, H, W) -> (N, 1, H, W) expected end-point error, pixels. */
  torch::Tensor forward(const torch::Tensor & evidence);

private:
  torch::nn::Sequential m_Fine{ nullptr };
  torch::nn::Sequential m_Coarse{ nullptr };
  torch::nn::Conv2d m_Head{ nullptr };
};
TORCH_MODULE(ConfidenceNetwork);

/** exp(-b): 1 where the expected error b (pixels) is 0, 0.37 where it is one pixel. */
torch::Tensor ConfidenceFromExpectedError(const torch::Tensor & expectedError);

/** A trained confidence network and what it was trained on. */
struct ConfidenceModel
{
  ConfidenceNetwork network{ nullptr };
  std::string trainingData; ///< free text: data, registration method, command line
  int64_t trainingSteps = 0;
};

/** Written atomically (beside the target, then renamed), CPU tensors whatever device trained them. */
void SaveConfidenceModel(const ConfidenceModel & model, const std::filesystem::path & path);

/** A missing, truncated or foreign file throws std::runtime_error with a one-line message naming it. The network is
 *  returned in evaluation mode on the CPU. */
ConfidenceModel LoadConfidenceModel(const std::filesystem::path & path);

/** The confidence model shipped with the project (Resources/Models, installed in share/URAFT/Models). */
inline constexpr const char * ShippedConfidenceModelFileName = "uraft-confidence.pt";

} // namespace uraft

#endif

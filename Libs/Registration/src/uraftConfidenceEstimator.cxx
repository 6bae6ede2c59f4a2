#include "uraftConfidenceEstimator.h"

#include "uraftForwardBackwardConfidence.h"
#include "uraftImageIO.h"
#include "uraftModelFile.h"
#include "uraftTensorImageBridge.h"

#include <mutex>
#include <stdexcept>

namespace uraft
{

ConfidenceEstimator::ConfidenceEstimator(ConfidenceNetwork network)
  : m_Network(std::move(network))
{}

ConfidenceEstimator
ConfidenceEstimator::Learned(const std::filesystem::path & path)
{
  if (!path.empty())
  {
    return ConfidenceEstimator(LoadConfidenceModel(path).network);
  }
  // Loaded once per process: every frame of a sequence and every copy of a method share it.
  static std::mutex guard;
  static ConfidenceNetwork shipped{ nullptr };
  const std::lock_guard<std::mutex> lock(guard);
  if (shipped.is_empty())
  {
    const auto file = ShippedModelPath(ShippedConfidenceModelFileName);
    if (file.empty())
    {
      throw std::runtime_error(std::string("the shipped confidence model ") + ShippedConfidenceModelFileName +
                               " is not installed beside the executable's models");
    }
    shipped = LoadConfidenceModel(file).network;
  }
  return ConfidenceEstimator(shipped);
}

ImageType::Pointer
ConfidenceEstimator::Estimate(const ImageType * fixed, const ImageType * movingOnGrid, const torch::Tensor & forward,
                              const torch::Tensor & backward) const
{
  if (!IsLearned())
  {
    return FieldConfidence(fixed, forward, backward);
  }
  torch::NoGradGuard noGradient;
  const auto evidence = ConfidenceEvidence(ImageToTensor(fixed).unsqueeze(0).unsqueeze(0),
                                           ImageToTensor(movingOnGrid).unsqueeze(0).unsqueeze(0),
                                           forward.unsqueeze(0), backward.unsqueeze(0));
  ConfidenceNetwork network = m_Network; // shares the module: forward is not const, and changes nothing
  return TensorToImage(ConfidenceFromExpectedError(network->forward(evidence))[0][0].contiguous(), fixed);
}

ImageType::Pointer
RegistrationConfidence(RegistrationMethod & method, const ImageType * fixed, const ImageType * moving,
                       const DisplacementFieldType * forward, const ConfidenceEstimator & estimator)
{
  const ImageType::Pointer movingOnGrid = ResampleOntoGrid(moving, fixed);
  if (!SameGrid(forward, fixed))
  {
    throw std::invalid_argument("the forward field must lie on the fixed image's grid");
  }
  const DisplacementFieldType::Pointer backward = method.Register(movingOnGrid, fixed, nullptr);
  return estimator.Estimate(fixed, movingOnGrid, DisplacementFieldToFlow(forward), DisplacementFieldToFlow(backward));
}

} // namespace uraft

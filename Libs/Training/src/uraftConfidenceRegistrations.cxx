#include "uraftConfidenceRegistrations.h"

#include "uraftRegistrationMethod.h"
#include "uraftSpatialTransformer.h"
#include "uraftTensorImageBridge.h"

#include <stdexcept>

namespace uraft
{

ConfidencePool
RegisterForConfidence(RegistrationMethod & method, const TrainingSample & labelled)
{
  if (!labelled.trueFlow.defined())
  {
    throw std::invalid_argument("confidence training needs pairs with a known flow");
  }
  auto grid = ImageType::New();
  ImageType::SizeType size;
  size[0] = static_cast<ImageType::SizeValueType>(labelled.fixed.size(3));
  size[1] = static_cast<ImageType::SizeValueType>(labelled.fixed.size(2));
  grid->SetRegions(ImageType::RegionType(size));
  std::vector<ConfidencePool> pools;
  for (int64_t i = 0; i < labelled.fixed.size(0); ++i)
  {
    const auto fixed = TensorToImage(labelled.fixed[i][0].to(torch::kFloat).contiguous(), grid);
    const auto moving = TensorToImage(labelled.moving[i][0].to(torch::kFloat).contiguous(), grid);
    const auto forward = DisplacementFieldToFlow(method.Register(fixed, moving, nullptr)).unsqueeze(0);
    const auto backward = DisplacementFieldToFlow(method.Register(moving, fixed, nullptr)).unsqueeze(0);
    const auto truth = labelled.trueFlow.slice(0, i, i + 1).to(torch::kFloat);
    pools.push_back({ ConfidenceEvidence(labelled.fixed.slice(0, i, i + 1), labelled.moving.slice(0, i, i + 1), forward,
                                         backward),
                      (forward - truth).pow(2).sum(1, true).sqrt(), InsideFrameMask(truth).to(torch::kFloat) });
  }
  return ConcatenatePools(pools);
}

} // namespace uraft

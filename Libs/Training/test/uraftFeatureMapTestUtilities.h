#ifndef uraftFeatureMapTestUtilities_h
#define uraftFeatureMapTestUtilities_h

#include <torch/torch.h>

namespace uraft::test
{

/** A constant flow of (x, y) pixels on the image grid of a (N, D, h, w) feature map: (N, 2, 8h, 8w). */
inline torch::Tensor
UniformFlow(const torch::Tensor & features, double x, double y)
{
  auto flow = torch::zeros({ features.size(0), 2, 8 * features.size(2), 8 * features.size(3) });
  flow.select(1, 0).fill_(x);
  flow.select(1, 1).fill_(y);
  return flow;
}

} // namespace uraft::test

#endif

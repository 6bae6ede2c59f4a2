#ifndef uraftShiftedTexture_h
#define uraftShiftedTexture_h

#include "uraftSpatialTransformer.h"
#include "uraftTrainingSample.h"

#include <random>

namespace uraft
{

/** Two textured 64x64 pairs whose moving image is the fixed one shifted by (1.5, -1.0) px: labelled training data
 *  that needs neither the simulator nor a recording. */
inline TrainingSample
ShiftedTexture(std::mt19937_64 & random)
{
  const auto seed = static_cast<int64_t>(random() >> 1);
  auto generator = at::detail::createCPUGenerator(seed);
  auto texture = torch::nn::functional::avg_pool2d(at::rand({ 2, 1, 80, 80 }, generator),
                                                   torch::nn::functional::AvgPool2dFuncOptions(3).stride(1));
  auto moving = texture.slice(2, 4, 68).slice(3, 4, 68) * 255;
  auto flow = torch::zeros({ 2, 2, 64, 64 });
  flow.select(1, 0).fill_(1.5);
  flow.select(1, 1).fill_(-1.0);
  return { WarpImage(moving, flow), moving, flow };
}

} // namespace uraft

#endif

#include "uraftDistillationPairs.h"

#include "uraftTensorImageBridge.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace uraft
{

namespace F = torch::nn::functional;

namespace
{

/** (H, W) pixels resized to height x width by area averaging, on a grid of unit spacing at the origin, so that the
 *  teacher's field is in pixels of it. */
ImageType::Pointer
Resized(const torch::Tensor & pixels, int64_t height, int64_t width)
{
  const auto resized = F::interpolate(pixels.unsqueeze(0).unsqueeze(0), F::InterpolateFuncOptions()
                                                                           .size(std::vector<int64_t>{ height, width })
                                                                           .mode(torch::kArea));
  auto grid = ImageType::New();
  ImageType::RegionType region;
  region.SetSize(0, static_cast<itk::SizeValueType>(width));
  region.SetSize(1, static_cast<itk::SizeValueType>(height));
  grid->SetRegions(region);
  return TensorToImage(resized[0][0], grid);
}

bool
Usable(const ImageSequence & sequence, const DistillationPairOptions & options)
{
  if (sequence.frames.size() < 2)
  {
    return false;
  }
  const auto size = sequence.frames.front()->GetLargestPossibleRegion().GetSize();
  const double longer = static_cast<double>(std::max(size[0], size[1]));
  const double shorter = static_cast<double>(std::min(size[0], size[1]));
  return shorter * std::min(1.0, options.minimumSide / longer) >= static_cast<double>(options.size);
}

} // namespace

TrainingSample
MakeDistillationPairs(const std::vector<ImageSequence> & sequences, const TeacherRegistration & teacher,
                      const DistillationPairOptions & options, const std::function<void(int)> & onPair)
{
  std::vector<const ImageSequence *> usable;
  for (const auto & sequence : sequences)
  {
    if (Usable(sequence, options))
    {
      usable.push_back(&sequence);
    }
  }
  if (usable.empty())
  {
    throw std::invalid_argument("no sequence has two frames whose shorter side reaches " +
                                std::to_string(options.size) + " pixels when the longer one is " +
                                std::to_string(static_cast<int>(options.minimumSide)));
  }

  std::mt19937_64 random(options.seed);
  std::vector<TrainingSample> pairs;
  while (static_cast<int>(pairs.size()) < options.count)
  {
    const ImageSequence & sequence = *usable[UniformIndex(random, static_cast<int64_t>(usable.size()))];
    const auto count = static_cast<int64_t>(sequence.frames.size());
    const int64_t gap = 1 + UniformIndex(random, std::min<int64_t>(options.maximumFrameGap, count - 1));
    int64_t fixedIndex = UniformIndex(random, count - gap);
    int64_t movingIndex = fixedIndex + gap;
    if (Uniform(random, 0.0, 1.0) < 0.5)
    {
      std::swap(fixedIndex, movingIndex);
    }
    const auto fixedPixels = ImageToTensor(sequence.frames[static_cast<std::size_t>(fixedIndex)]);
    const auto movingPixels = ImageToTensor(sequence.frames[static_cast<std::size_t>(movingIndex)]);
    const int64_t height = fixedPixels.size(0);
    const int64_t width = fixedPixels.size(1);
    const double side = Uniform(random, options.minimumSide, options.maximumSide);
    const double scale = std::min(1.0, side / static_cast<double>(std::max(height, width)));
    const int64_t scaledHeight = std::max(options.size, std::lround(static_cast<double>(height) * scale));
    const int64_t scaledWidth = std::max(options.size, std::lround(static_cast<double>(width) * scale));
    const auto fixed = Resized(fixedPixels, scaledHeight, scaledWidth);
    const auto moving = Resized(movingPixels, scaledHeight, scaledWidth);
    const auto flow = DisplacementFieldToFlow(teacher(fixed, moving)); // (2, H, W), pixels of the resized grid
    const auto fixedScaled = ImageToTensor(fixed);
    const auto movingScaled = ImageToTensor(moving);

    // Crops mostly outside the imaged area teach little: the richest of a few.
    int64_t top = 0, left = 0;
    double bestContent = -1.0;
    for (int attempt = 0; attempt < 8 && bestContent < options.minimumContent; ++attempt)
    {
      const int64_t tryTop = UniformIndex(random, scaledHeight - options.size + 1);
      const int64_t tryLeft = UniformIndex(random, scaledWidth - options.size + 1);
      const auto candidate = fixedScaled.slice(0, tryTop, tryTop + options.size).slice(1, tryLeft, tryLeft + options.size);
      const double content = (candidate > candidate.min() + 2.0).to(torch::kFloat).mean().item<double>();
      if (content > bestContent)
      {
        bestContent = content;
        top = tryTop;
        left = tryLeft;
      }
    }
    const auto crop = [&](const torch::Tensor & image) { // (..., H, W) to (1, ..., S, S)
      return image.slice(-2, top, top + options.size).slice(-1, left, left + options.size).unsqueeze(0).clone();
    };
    TrainingSample pair;
    pair.fixed = crop(fixedScaled.unsqueeze(0));
    pair.moving = crop(movingScaled.unsqueeze(0));
    pair.teacherFlow = crop(flow);
    pairs.push_back(std::move(pair));
    if (onPair)
    {
      onPair(static_cast<int>(pairs.size()));
    }
  }
  return ConcatenateSamples(pairs);
}

} // namespace uraft

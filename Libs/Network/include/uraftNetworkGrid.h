#ifndef uraftNetworkGrid_h
#define uraftNetworkGrid_h

#include "uraftImagePreprocessing.h"

#include <torch/torch.h>

#include <array>

namespace uraft
{

/** The grid the network sees of images of one size, as RAFT's InputPadder: the images resampled by the network
 *  scale (shrinking stops at MinimumSize), then replicate-padded at the bottom and right to a multiple of 8 and to
 *  at least MinimumPaddedSize pixels, which its 4-level correlation pyramid needs. Flows travel the same way,
 *  their vectors rescaled to the pixels of each grid. */
class NetworkGrid
{
public:
  /** Smaller images are refused. */
  static constexpr int64_t MinimumSize = 16;
  static constexpr int64_t MinimumPaddedSize = 64;

  NetworkGrid() = default;
  /** Throws std::runtime_error for an image under MinimumSize on a side. */
  NetworkGrid(int64_t height, int64_t width, double scale);

  /** The images' own height and width. */
  std::array<int64_t, 2> ImageSize() const { return { m_Height, m_Width }; }
  /** Height and width of the resampled images, before padding. */
  std::array<int64_t, 2> ScaledSize() const { return m_Scaled; }
  /** Height and width the network computes on. */
  std::array<int64_t, 2> PaddedSize() const { return { m_Scaled[0] + m_Padding.bottom, m_Scaled[1] + m_Padding.right }; }
  bool IsDefined() const { return m_Height > 0; }

  /** (N, C, H, W) images of ImageSize resampled to ScaledSize. */
  torch::Tensor Resample(const torch::Tensor & images) const;
  /** (N, C, H, W) images of ScaledSize padded to PaddedSize. */
  torch::Tensor Pad(const torch::Tensor & images) const;
  /** (N, 2, H, W) flows of ImageSize in pixels, as the network sees them: resampled and padded. */
  torch::Tensor FlowsToNetwork(const torch::Tensor & flows) const;
  /** (N, 2, H, W) flows of PaddedSize, back on the images' grid: unpadded and resampled. */
  torch::Tensor FlowsFromNetwork(const torch::Tensor & flows) const;

  /** A side of `length` pixels resampled by `scale`: shrinking stops at MinimumSize and leaves a side already below
   *  it as it is. */
  static int64_t ScaledLength(int64_t length, double scale);
  /** A side of the scaled images once padded. */
  static int64_t PaddedLength(int64_t scaledLength);

private:
  int64_t m_Height = 0;
  int64_t m_Width = 0;
  std::array<int64_t, 2> m_Scaled{ 0, 0 };
  Padding m_Padding;
};

} // namespace uraft

#endif

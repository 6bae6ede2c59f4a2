#ifndef uraftCorrelationPyramid_h
#define uraftCorrelationPyramid_h

#include <torch/torch.h>

#include <vector>

namespace uraft
{

/** RAFT's all-pairs correlation volume with an average-pooled pyramid over the moving image's axes.
 *  Memory grows with the square of the feature-map size: (H W)^2 values at the finest level.
 *  Correlation is linear in the moving features, so each coarser level correlates with average-pooled moving
 *  features: the same values as pooling the volume, at a fraction of its cost. */
class CorrelationPyramid
{
public:
  /** fixedFeatures, movingFeatures: (N, D, H, W). */
  CorrelationPyramid(const torch::Tensor & fixedFeatures, const torch::Tensor & movingFeatures, int levels, int radius);

  /** Samples a (2r+1)^2 window at every level around `coordinates` (N, 2, H, W; x then y, in feature pixels).
   *  Returns (N, levels (2r+1)^2, H, W). */
  torch::Tensor Lookup(const torch::Tensor & coordinates) const;

  /** Bytes the volume would take for feature maps of this size (float32, all levels). */
  static double MemoryBytes(int64_t batch, int64_t height, int64_t width, int levels);

private:
  std::vector<torch::Tensor> m_Levels; ///< (N H W, 1, H / 2^l, W / 2^l)
  int m_Radius;
  int64_t m_Batch, m_Height, m_Width;
};

/** RAFT's all-pairs correlation: the dot product of every fixed feature vector (N, D, h, w) with every moving one
 *  (N, D, h', w'), divided by sqrt(D). Returns (N, h w, h' w'). */
torch::Tensor AllPairsCorrelation(const torch::Tensor & fixedFeatures, const torch::Tensor & movingFeatures);

/** Bilinear sampling of `image` (N, C, H, W) at pixel coordinates `grid` (N, h, w, 2; x then y), zero outside. */
torch::Tensor BilinearSample(const torch::Tensor & image, const torch::Tensor & grid);

/** Pixel coordinates (N, 2, H, W) of every pixel centre, x then y. */
torch::Tensor CoordinateGrid(int64_t batch, int64_t height, int64_t width, const torch::TensorOptions & options);

} // namespace uraft

#endif

#ifndef uraftOnDemandCorrelation_h
#define uraftOnDemandCorrelation_h

#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

namespace uraft
{

/** How RAFT computes the correlation it looks up at every refinement step. A runtime choice: it changes neither
 *  the weights nor the model file, and both ways give the same values up to float rounding. */
enum class CorrelationMode
{
  Auto,     ///< OnDemand from AutoOnDemandFeaturePixels on (512 x 512 images) and for a single refinement iteration
            ///< (the volume would serve one lookup), AllPairs otherwise
  AllPairs, ///< CorrelationPyramid: the all-pairs volume, built once per frame; memory grows as (H W)^2
  OnDemand  ///< OnDemandCorrelation: windows computed at every lookup; memory grows as H W
};

/** "auto", "allPairs", "onDemand". */
std::string ToString(CorrelationMode mode);
/** Inverse of ToString; throws std::invalid_argument naming the accepted values. */
CorrelationMode ParseCorrelationMode(const std::string & name);

/** Feature-map pixels (per image) from which CorrelationMode::Auto computes the correlation on demand: 64 x 64,
 *  the grid of a 512 x 512 image, whose all-pairs pyramid takes ~90 MB per image pair (1.4 GB at 1024 x 1024). */
constexpr int64_t AutoOnDemandFeaturePixels = 64 * 64;

/** True when `mode` computes the correlation of (height x width) feature maps on demand for `iterations`
 *  refinement steps (0: not known, taken as many). */
bool UsesOnDemandCorrelation(CorrelationMode mode, int64_t height, int64_t width, int iterations = 0);

/** RAFT's correlation lookup without the all-pairs volume (the "alternate_corr" of Teed & Deng 2020): the
 *  moving features are average-pooled into a pyramid once, and each lookup correlates every fixed feature vector
 *  (/ sqrt(D)) with the moving feature vectors around its coordinate at every level.
 *
 *  Since correlation is linear in the moving features, averaging the volume over 2 x 2 moving pixels equals
 *  correlating with 2 x 2-averaged features, and bilinear sampling of the volume equals correlating with the
 *  bilinearly interpolated features: Lookup gives CorrelationPyramid::Lookup's values up to float rounding, zero
 *  outside the map included. As the window's offsets are whole pixels, all its samples share the centre's
 *  fractional weights: each lookup gathers the (2r+2)^2 integer neighbours' feature vectors, takes their dot
 *  products with the fixed vector and interpolates those. The work goes a few rows of fixed pixels at a time, so
 *  memory stays linear in the number of pixels; each lookup costs O(H W D levels (2r+2)^2), at every step.
 *  Differentiable with respect to both feature maps; without autograd on the CPU (inference), one fused pass
 *  reads the neighbours in place instead of gathering copies. */
class OnDemandCorrelation
{
public:
  /** fixedFeatures, movingFeatures: (N, D, H, W). `chunkBytes` bounds the scratch memory of one chunk of rows
   *  (the gathered neighbour feature vectors). */
  OnDemandCorrelation(const torch::Tensor & fixedFeatures, const torch::Tensor & movingFeatures, int levels,
                      int radius, double chunkBytes = DefaultChunkBytes);

  /** As CorrelationPyramid::Lookup: `coordinates` (N, 2, H, W; x then y, in feature pixels) to
   *  (N, levels (2r+1)^2, H, W), window index i (2r+1) + j at offset (x, y) = (j - r, i - r). */
  torch::Tensor Lookup(const torch::Tensor & coordinates) const;

  /** Rows of fixed pixels per chunk. */
  int64_t RowsPerChunk() const { return m_RowsPerChunk; }

  /** Bytes held for feature maps of this size (float32): the fixed features and the moving pyramid (copied
   *  channels last), the scratch of one chunk (at most `chunkBytes`, less for small maps) and the lookup
   *  result; no quadratic term. */
  static double MemoryBytes(int64_t batch, int64_t height, int64_t width, int64_t dimension, int levels, int radius,
                            double chunkBytes = DefaultChunkBytes);

  static constexpr double DefaultChunkBytes = 32.0e6;

private:
  /** The lookup without autograd on the CPU: per pixel and level, the dot products with the integer neighbours
   *  read in place and their interpolation, in parallel over rows. */
  torch::Tensor FusedLookup(const torch::Tensor & coordinates) const;
  static int64_t ChunkRows(int64_t batch, int64_t height, int64_t width, int64_t dimension, int radius,
                           double chunkBytes);

  torch::Tensor m_Fixed;               ///< (N, H, W, D) / sqrt(D), channels last
  std::vector<torch::Tensor> m_Moving; ///< (N (H_l + 2) (W_l + 2), D): level l with a zero border, channels last
  std::vector<std::pair<int64_t, int64_t>> m_LevelSizes; ///< (H_l, W_l) = sizes after l 2 x 2 poolings
  torch::Tensor m_Steps;               ///< -r .. r+1, the integer neighbours' offsets
  int m_Radius;
  int64_t m_Batch, m_Dimension, m_Height, m_Width;
  int64_t m_RowsPerChunk;
  bool m_Fused; ///< inference on the CPU: one pass over the pixels, no gathered copies (FusedLookup)
};

} // namespace uraft

#endif

#include "uraftOnDemandCorrelation.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace uraft
{

namespace F = torch::nn::functional;

namespace
{

/** Dot product of two float vectors, with independent partial sums that the compiler vectorises. */
inline float
Dot(const float * a, const float * b, int64_t n)
{
  std::array<float, 16> partial{}; // one AVX-512 register, two AVX2 or four SSE ones
  int64_t i = 0;
  for (; i + 16 <= n; i += 16)
  {
    for (int k = 0; k < 16; ++k)
    {
      partial[k] += a[i + k] * b[i + k];
    }
  }
  float sum = 0.0f;
  for (; i < n; ++i)
  {
    sum += a[i] * b[i];
  }
  for (float value : partial)
  {
    sum += value;
  }
  return sum;
}

/** What FusedLookup's rows share: feature maps (pixel-major, the moving levels zero-bordered) and the output. */
struct RowLookup
{
  int64_t height;
  int64_t width;
  int64_t dimension;
  int radius;
  const std::vector<std::pair<int64_t, int64_t>> * levelSizes;
  const float * fixed;
  const float * coordinate;
  const float * const * moving;
  float * out;
};

// The dot products are most of a lookup's time: compiled for AVX-512 and AVX2 as well as the baseline, the best
// one picked at load time, so that the portable build still uses the wide vectors a CPU has.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#  define URAFT_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#  define URAFT_VECTOR_CLONES
#endif

/** Correlation window of every pixel of row y of batch item n, at every level; scratch holds (2r+2)^2 floats. */
URAFT_VECTOR_CLONES void
CorrelateRow(const RowLookup & g, int64_t n, int64_t y, float * scratch)
{
  const int64_t window = 2 * g.radius + 1;
  const int64_t span = window + 1;
  const int64_t levels = static_cast<int64_t>(g.levelSizes->size());
  const int64_t channels = levels * window * window;
  const int64_t plane = g.height * g.width;
  // Each pixel's neighbours are read in place (no gathered copy): (2r+2)^2 dot products per pixel and level.
  for (int64_t x = 0; x < g.width; ++x)
  {
    const int64_t pixel = y * g.width + x;
    const float * f = g.fixed + ((n * g.height + y) * g.width + x) * g.dimension;
    const float cx = g.coordinate[(n * 2) * plane + pixel];
    const float cy = g.coordinate[(n * 2 + 1) * plane + pixel];
    for (int64_t level = 0; level < levels; ++level)
    {
      const auto [height, width] = (*g.levelSizes)[static_cast<size_t>(level)];
      const int64_t paddedWidth = width + 2;
      const float scale = 1.0f / static_cast<float>(int64_t{ 1 } << level);
      // As grid_sample with align_corners does, a level one pixel wide (high) is read at that pixel only.
      // Coordinates far outside (or not finite) read only the zero border.
      auto bounded = [](float value) { return std::isfinite(value) ? std::clamp(value, -1.0e6f, 1.0e6f) : -1.0e6f; };
      const float lx = width > 1 ? bounded(cx * scale) : 0.0f;
      const float ly = height > 1 ? bounded(cy * scale) : 0.0f;
      const float x0 = std::floor(lx);
      const float y0 = std::floor(ly);
      const float wx = lx - x0;
      const float wy = ly - y0;
      const float * base = g.moving[level] + n * (height + 2) * paddedWidth * g.dimension;
      for (int64_t a = 0; a < span; ++a)
      {
        const int64_t row =
          height > 1 ? std::clamp<int64_t>(static_cast<int64_t>(y0) + a - g.radius, -1, height) + 1 : 1;
        for (int64_t b = 0; b < span; ++b)
        {
          const int64_t column =
            width > 1 ? std::clamp<int64_t>(static_cast<int64_t>(x0) + b - g.radius, -1, width) + 1 : 1;
          const bool border = row == 0 || row == height + 1 || column == 0 || column == width + 1;
          scratch[static_cast<size_t>(a * span + b)] =
            border ? 0.0f : Dot(f, base + (row * paddedWidth + column) * g.dimension, g.dimension);
        }
      }
      float * target = g.out + (n * channels + level * window * window) * plane + pixel;
      for (int64_t i = 0; i < window; ++i)
      {
        for (int64_t j = 0; j < window; ++j)
        {
          const float * c = scratch + i * span + j;
          const float top = c[0] + wx * (c[1] - c[0]);
          const float bottom = c[span] + wx * (c[span + 1] - c[span]);
          target[(i * window + j) * plane] = top + wy * (bottom - top);
        }
      }
    }
  }
}

} // namespace

std::string
ToString(CorrelationMode mode)
{
  switch (mode)
  {
    case CorrelationMode::AllPairs:
      return "allPairs";
    case CorrelationMode::OnDemand:
      return "onDemand";
    case CorrelationMode::Auto:
      break;
  }
  return "auto";
}

CorrelationMode
ParseCorrelationMode(const std::string & name)
{
  for (auto mode : { CorrelationMode::Auto, CorrelationMode::AllPairs, CorrelationMode::OnDemand })
  {
    if (name == ToString(mode))
    {
      return mode;
    }
  }
  throw std::invalid_argument("unknown correlation mode '" + name + "' (expected auto, allPairs or onDemand)");
}

bool
UsesOnDemandCorrelation(CorrelationMode mode, int64_t height, int64_t width, int iterations)
{
  if (mode == CorrelationMode::Auto)
  {
    // One lookup costs less than building the volume for it: a 256 x 256 frame in one iteration, 31 -> 28 ms.
    return height * width >= AutoOnDemandFeaturePixels || iterations == 1;
  }
  return mode == CorrelationMode::OnDemand;
}

int64_t
OnDemandCorrelation::ChunkRows(int64_t batch, int64_t height, int64_t width, int64_t dimension, int radius,
                               double chunkBytes)
{
  const double neighbours = static_cast<double>((2 * radius + 2) * (2 * radius + 2));
  // The gathered neighbour feature vectors, per row of fixed pixels (their correlations are D times smaller).
  const double bytesPerRow = static_cast<double>(batch * dimension * width) * neighbours * sizeof(float);
  const auto rows = static_cast<int64_t>(chunkBytes / std::max(bytesPerRow, 1.0));
  return std::clamp<int64_t>(rows, 1, std::max<int64_t>(height, 1));
}

OnDemandCorrelation::OnDemandCorrelation(const torch::Tensor & fixedFeatures,
                                         const torch::Tensor & movingFeatures,
                                         int levels,
                                         int radius,
                                         double chunkBytes)
  : m_Radius(radius)
  , m_Batch(fixedFeatures.size(0))
  , m_Dimension(fixedFeatures.size(1))
  , m_Height(fixedFeatures.size(2))
  , m_Width(fixedFeatures.size(3))
{
  TORCH_CHECK(fixedFeatures.dim() == 4 && fixedFeatures.sizes() == movingFeatures.sizes(),
              "fixed and moving features must be (N, D, H, W) of one size");
  TORCH_CHECK(levels > 0 && radius >= 0, "at least one level and a non-negative radius are needed");
  // Channels last, so that a pixel's feature vector is contiguous for the gathers and products.
  m_Fixed = (fixedFeatures / std::sqrt(static_cast<double>(m_Dimension))).permute({ 0, 2, 3, 1 }).contiguous();
  auto moving = movingFeatures;
  for (int level = 0; level < levels; ++level)
  {
    if (level > 0)
    {
      moving = F::avg_pool2d(moving, F::AvgPool2dFuncOptions(2).stride(2));
    }
    // A border of zeros: every neighbour outside the map reads it (indices are clamped into the border).
    auto padded = F::pad(moving, F::PadFuncOptions({ 1, 1, 1, 1 }));
    m_LevelSizes.push_back({ moving.size(2), moving.size(3) });
    m_Moving.push_back(padded.permute({ 0, 2, 3, 1 }).reshape({ -1, m_Dimension }).contiguous());
  }
  m_Steps = torch::arange(-radius, radius + 2, fixedFeatures.options().dtype(torch::kLong).requires_grad(false));
  m_RowsPerChunk = ChunkRows(m_Batch, m_Height, m_Width, m_Dimension, radius, chunkBytes);
  m_Fused = !(torch::GradMode::is_enabled() && (fixedFeatures.requires_grad() || movingFeatures.requires_grad())) &&
            fixedFeatures.device().is_cpu() && fixedFeatures.scalar_type() == torch::kFloat &&
            movingFeatures.scalar_type() == torch::kFloat;
}

torch::Tensor
OnDemandCorrelation::FusedLookup(const torch::Tensor & coordinates) const
{
  const int64_t window = 2 * m_Radius + 1;
  const int64_t span = window + 1;
  const int64_t levels = static_cast<int64_t>(m_Moving.size());
  const int64_t channels = levels * window * window;
  auto output = torch::empty({ m_Batch, channels, m_Height, m_Width }, m_Fixed.options());
  const auto points = coordinates.to(torch::kFloat).contiguous();
  const float * coordinate = points.data_ptr<float>();
  const float * fixed = m_Fixed.data_ptr<float>();
  float * out = output.data_ptr<float>();
  std::vector<const float *> moving;
  for (const auto & level : m_Moving)
  {
    moving.push_back(level.data_ptr<float>());
  }
  const RowLookup lookup{ m_Height, m_Width, m_Dimension, m_Radius, &m_LevelSizes, fixed, coordinate, moving.data(), out };
  // One task per row of fixed pixels.
  at::parallel_for(0, m_Batch * m_Height, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> correlation(static_cast<size_t>(span * span));
    for (int64_t task = begin; task < end; ++task)
    {
      CorrelateRow(lookup, task / m_Height, task % m_Height, correlation.data());
    }
  });
  return output;
}

torch::Tensor
OnDemandCorrelation::Lookup(const torch::Tensor & coordinates) const
{
  TORCH_CHECK(coordinates.dim() == 4 && coordinates.size(0) == m_Batch && coordinates.size(1) == 2 &&
                coordinates.size(2) == m_Height && coordinates.size(3) == m_Width,
              "coordinates must be (N, 2, H, W) on the feature grid");
  if (m_Fused && coordinates.device().is_cpu())
  {
    return FusedLookup(coordinates);
  }
  const int64_t span = 2 * m_Radius + 2; // integer neighbours of a window of 2r+1 fractional positions
  const auto longOptions = coordinates.options().dtype(torch::kLong).requires_grad(false);

  std::vector<torch::Tensor> chunks;
  chunks.reserve(static_cast<size_t>((m_Height + m_RowsPerChunk - 1) / m_RowsPerChunk));
  for (int64_t row = 0; row < m_Height; row += m_RowsPerChunk)
  {
    const int64_t rows = std::min(m_RowsPerChunk, m_Height - row);
    const int64_t points = rows * m_Width;
    auto centres = coordinates.narrow(2, row, rows).permute({ 0, 2, 3, 1 }).reshape({ m_Batch, points, 2 });
    auto fixed = m_Fixed.narrow(1, row, rows).reshape({ m_Batch * points, m_Dimension, 1 });
    std::vector<torch::Tensor> levels;
    levels.reserve(m_Moving.size());
    for (size_t level = 0; level < m_Moving.size(); ++level)
    {
      const auto [height, width] = m_LevelSizes[level];
      const int64_t paddedWidth = width + 2;
      const int64_t paddedPixels = (height + 2) * paddedWidth;
      auto centre = centres / std::pow(2.0, static_cast<double>(level));
      auto x = centre.select(2, 0);
      auto y = centre.select(2, 1);
      auto x0 = torch::floor(x);
      auto y0 = torch::floor(y);
      auto wx = (x - x0).view({ m_Batch, points, 1, 1 });
      auto wy = (y - y0).view({ m_Batch, points, 1, 1 });
      // Padded indices of the span x span integer neighbours; outside the map they land on the zero border.
      auto xi = (x0.to(torch::kLong).unsqueeze(-1) + m_Steps).clamp(-1, width) + 1;  // (N, points, span)
      auto yi = (y0.to(torch::kLong).unsqueeze(-1) + m_Steps).clamp(-1, height) + 1; // (N, points, span)
      // As grid_sample with align_corners (CorrelationPyramid's BilinearSample) does, every sample of a level one
      // pixel wide (high) reads that pixel, whatever its coordinate.
      if (width == 1)
      {
        xi = torch::ones_like(xi);
        wx = torch::zeros_like(wx);
      }
      if (height == 1)
      {
        yi = torch::ones_like(yi);
        wy = torch::zeros_like(wy);
      }
      auto batchStart = (torch::arange(m_Batch, longOptions) * paddedPixels).view({ m_Batch, 1, 1, 1 });
      auto index = yi.unsqueeze(-1) * paddedWidth + xi.unsqueeze(-2) + batchStart;  // (N, points, span, span)
      auto neighbours = m_Moving[level].index_select(0, index.reshape({ -1 })).view({ m_Batch * points, span * span, m_Dimension });
      auto correlation = torch::bmm(neighbours, fixed).view({ m_Batch, points, span, span });
      // Bilinear interpolation of the integer-position correlations: the window offsets are whole pixels, so all
      // its samples share the centre's fractional weights (as grid_sample with zero padding weighs them).
      auto left = correlation.narrow(3, 0, span - 1);
      auto horizontal = left + wx * (correlation.narrow(3, 1, span - 1) - left);
      auto top = horizontal.narrow(2, 0, span - 1);
      auto window = top + wy * (horizontal.narrow(2, 1, span - 1) - top); // (N, points, 2r+1, 2r+1): y, x
      levels.push_back(window.reshape({ m_Batch, points, (span - 1) * (span - 1) }));
    }
    chunks.push_back(torch::cat(levels, -1).view({ m_Batch, rows, m_Width, -1 }));
  }
  auto lookup = chunks.size() == 1 ? chunks.front() : torch::cat(chunks, 1); // (N, H, W, levels window)
  return lookup.permute({ 0, 3, 1, 2 }).contiguous();
}

double
OnDemandCorrelation::MemoryBytes(int64_t batch, int64_t height, int64_t width, int64_t dimension, int levels,
                                 int radius, double chunkBytes)
{
  // Fixed features and the zero-bordered moving pyramid, channels last.
  double features = static_cast<double>(height * width);
  for (int level = 0; level < levels; ++level)
  {
    features += static_cast<double>(((height >> level) + 2) * ((width >> level) + 2));
  }
  features *= static_cast<double>(batch * dimension) * sizeof(float);
  const double neighbours = static_cast<double>((2 * radius + 2) * (2 * radius + 2));
  const auto rows = ChunkRows(batch, height, width, dimension, radius, chunkBytes);
  const double scratch = static_cast<double>(batch * dimension * rows * width) * neighbours * sizeof(float);
  // The lookup result itself, as for the all-pairs pyramid.
  const double window = static_cast<double>((2 * radius + 1) * (2 * radius + 1));
  const double result = static_cast<double>(batch * height * width) * levels * window * sizeof(float);
  return features + scratch + result;
}

} // namespace uraft

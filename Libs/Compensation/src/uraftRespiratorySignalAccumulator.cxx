#include "uraftRespiratorySignalAccumulator.h"

#include "uraftImageIO.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace uraft
{
namespace
{

constexpr std::size_t GramFrames = 1024;      // up to here the Gram matrix; beyond, the covariance
constexpr std::size_t MaximumPixels = 16384;
constexpr std::size_t PixelFrames = 1u << 22; // samples kept up to GramFrames frames
constexpr std::size_t CovariancePixels = 512;

/** Linear indices of the region's pixels, on a sub-grid of at most `maximum` pixels. */
std::vector<std::size_t> SamplePixels(const itk::ImageBase<2> * grid, const MetricRegion & region,
                                      std::size_t maximum)
{
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  const auto start = grid->GetLargestPossibleRegion().GetIndex();
  const std::size_t pixels = size[0] * size[1];
  const std::size_t m = region.borderMargin;
  auto stride = std::max<std::size_t>(
    1, static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(pixels) / static_cast<double>(maximum)))));
  // The square-root estimate can leave a few too many: (n + s - 1) / s points along an axis of n.
  auto along = [m, &stride](std::size_t n) { return n > 2 * m ? (n - 2 * m + stride - 1) / stride : 0; };
  while (along(size[0]) * along(size[1]) > maximum)
  {
    ++stride;
  }
  if (region.mask && !SameGrid(region.mask, grid))
  {
    throw std::invalid_argument("the metric region's mask must lie on the fields' grid");
  }
  std::vector<std::size_t> indices;
  for (std::size_t y = m; y + m < size[1]; y += stride)
  {
    for (std::size_t x = m; x + m < size[0]; x += stride)
    {
      if (region.mask)
      {
        const MaskImageType::IndexType index{ { start[0] + static_cast<itk::IndexValueType>(x),
                                                start[1] + static_cast<itk::IndexValueType>(y) } };
        if (region.mask->GetPixel(index) == 0)
        {
          continue;
        }
      }
      indices.push_back(y * size[0] + x);
    }
  }
  if (indices.empty())
  {
    throw std::invalid_argument("the metric region holds no pixel");
  }
  return indices;
}

} // namespace

RespiratorySignalAccumulator::RespiratorySignalAccumulator(const itk::ImageBase<2> * grid, std::size_t frames,
                                                           RespiratorySignalMethod method, const MetricRegion & region)
  : m_Grid(ImageType::New())
  , m_Method(method)
  , m_MeanAxial(frames, 0.0)
{
  m_Grid->CopyInformation(grid);
  m_Grid->SetRegions(grid->GetLargestPossibleRegion());
  if (frames == 0)
  {
    throw std::invalid_argument("the displacement-field sequence is empty");
  }
  const std::size_t maximum =
    frames <= GramFrames ? std::min(MaximumPixels, PixelFrames / frames) : CovariancePixels;
  m_Pixels = SamplePixels(grid, region, maximum);
  // The axial direction in physical space: the image's second axis.
  const auto direction = grid->GetDirection();
  m_Axial[0] = direction[0][1];
  m_Axial[1] = direction[1][1];
  if (method == RespiratorySignalMethod::PrincipalComponent && frames >= 2)
  {
    m_Samples = Eigen::MatrixXf::Zero(static_cast<Eigen::Index>(2 * m_Pixels.size()), static_cast<Eigen::Index>(frames));
  }
}

void RespiratorySignalAccumulator::Add(std::size_t index, const DisplacementFieldType * field)
{
  if (index >= m_MeanAxial.size())
  {
    throw std::out_of_range("RespiratorySignalAccumulator: frame " + std::to_string(index) + " of " +
                            std::to_string(m_MeanAxial.size()));
  }
  if (!field || !SameGrid(field, m_Grid))
  {
    throw std::invalid_argument("the displacement fields of a sequence must share one grid");
  }
  const VectorType * buffer = field->GetBufferPointer();
  const double p = static_cast<double>(m_Pixels.size());
  double axial = 0.0;
  float * column = m_Samples.size() > 0 ? m_Samples.col(static_cast<Eigen::Index>(index)).data() : nullptr;
  for (std::size_t j = 0; j < m_Pixels.size(); ++j)
  {
    const VectorType & u = buffer[m_Pixels[j]];
    axial += (m_Axial[0] * u[0] + m_Axial[1] * u[1]) / p;
    if (column)
    {
      column[2 * j] = u[0];
      column[2 * j + 1] = u[1];
    }
  }
  m_MeanAxial[index] = axial;
}

std::vector<double> RespiratorySignalAccumulator::Signal() const
{
  if (m_Samples.size() == 0)
  {
    return m_MeanAxial;
  }
  const std::size_t frames = m_MeanAxial.size();
  const double p = static_cast<double>(m_Pixels.size());
  std::vector<double> signal(frames);
  const auto rows = m_Samples.rows();
  const Eigen::VectorXd mean = m_Samples.cast<double>().rowwise().mean();
  if (frames <= static_cast<std::size_t>(rows))
  {
    // Gram matrix of the samples centred over time (frames x frames): score = sqrt(lambda) v, per pixel RMS / sqrt(p).
    const Eigen::MatrixXd centred = m_Samples.cast<double>().colwise() - mean;
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(frames), static_cast<Eigen::Index>(frames));
    gram.selfadjointView<Eigen::Lower>().rankUpdate(centred.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
    if (solver.info() != Eigen::Success)
    {
      throw std::runtime_error("the principal component analysis of the displacement fields failed");
    }
    const Eigen::Index last = static_cast<Eigen::Index>(frames) - 1;
    const double lambda = std::max(0.0, solver.eigenvalues()(last));
    for (std::size_t i = 0; i < frames; ++i)
    {
      signal[i] = std::sqrt(lambda / p) * solver.eigenvectors()(static_cast<Eigen::Index>(i), last);
    }
  }
  else
  {
    // Covariance of the pixels (2 p x 2 p), summed over blocks of frames: score = the centred samples along its
    // first eigenvector, per pixel RMS / sqrt(p).
    constexpr Eigen::Index Block = 1024;
    Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(rows, rows);
    const auto columns = static_cast<Eigen::Index>(frames);
    for (Eigen::Index first = 0; first < columns; first += Block)
    {
      const Eigen::Index count = std::min(Block, columns - first);
      const Eigen::MatrixXd centred = m_Samples.middleCols(first, count).cast<double>().colwise() - mean;
      covariance.selfadjointView<Eigen::Lower>().rankUpdate(centred);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
    if (solver.info() != Eigen::Success)
    {
      throw std::runtime_error("the principal component analysis of the displacement fields failed");
    }
    const Eigen::VectorXd component = solver.eigenvectors().col(rows - 1);
    for (std::size_t i = 0; i < frames; ++i)
    {
      const auto column = m_Samples.col(static_cast<Eigen::Index>(i)).cast<double>();
      signal[i] = (column - mean).dot(component) / std::sqrt(p);
    }
  }
  // Sign: positive where the mean axial displacement is.
  const double axialMean = std::accumulate(m_MeanAxial.begin(), m_MeanAxial.end(), 0.0) / static_cast<double>(frames);
  double correlation = 0.0;
  for (std::size_t i = 0; i < frames; ++i)
  {
    correlation += signal[i] * (m_MeanAxial[i] - axialMean);
  }
  if (correlation < 0.0)
  {
    for (double & value : signal)
    {
      value = -value;
    }
  }
  return signal;
}

} // namespace uraft

#include "uraftBenchmarkData.h"

#include "uraftKnownMotionPair.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSequenceIO.h"
#include "uraftUltrasoundSimulator.h"
#ifdef URAFT_BENCHMARK_HAVE_COMPENSATION
#  include "uraftRespiratorySpectrum.h"
#endif

#include "itkImageRegionConstIteratorWithIndex.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>

namespace uraft::benchmark
{
namespace
{

bool
Inside(const itk::Index<2> & index, const itk::ImageRegion<2> & region, unsigned margin)
{
  for (unsigned d = 0; d < 2; ++d)
  {
    const auto low = region.GetIndex(d) + static_cast<itk::IndexValueType>(margin);
    const auto high = region.GetIndex(d) + static_cast<itk::IndexValueType>(region.GetSize(d)) -
                      static_cast<itk::IndexValueType>(margin);
    if (index[d] < low || index[d] >= high)
    {
      return false;
    }
  }
  return true;
}

bool
InRegion(const itk::Index<2> & index, const itk::ImageRegion<2> & region, const MetricRegion & metricRegion)
{
  if (!Inside(index, region, metricRegion.borderMargin))
  {
    return false;
  }
  return metricRegion.mask == nullptr || metricRegion.mask->GetPixel(index) != 0;
}

} // namespace

Dataset
SimulatedDataset(const std::string & tissue, const SimulationSettings & settings, std::uint64_t seed)
{
  RespiratorySimulationParameters p;
  p.width = settings.size;
  p.height = settings.size;
  p.spacing = settings.spacing;
  p.tissue = TissueFromString(tissue);
  p.numberOfFrames = std::max(2u, settings.frames);
  p.frameRate = settings.frameRate;
  p.outOfPlane = settings.outOfPlane;
  p.seed = seed;
  const auto simulation = SimulateRespiratoryUltrasound(p);

  Dataset dataset;
  dataset.name = tissue;
  dataset.source = "simulated";
  dataset.sequence = true;
  dataset.frameRate = settings.frameRate;
  dataset.trueRate = simulation.respirationRate;
  dataset.pixelSpacing = settings.spacing;
  const auto & frames = simulation.sequence.frames;
  for (size_t i = 1; i < frames.size(); ++i)
  {
    dataset.pairs.push_back({ frames.front(), frames[i], simulation.groundTruth.fields[i] });
  }
  const auto region = EvaluationRegion(frames.front());
  std::vector<double> signal{ 0.0 };
  for (const auto & pair : dataset.pairs)
  {
    signal.push_back(MeanAxialDisplacement(pair.truth, region));
  }
  dataset.truthSignalRate = RespirationRate(signal, dataset.frameRate);
  dataset.description = "simulated " + tissue + ", " + std::to_string(settings.size) + " px, " +
                        std::to_string(p.numberOfFrames) + " frames at " + std::to_string(settings.frameRate).substr(0, 4) +
                        " fps, seed " + std::to_string(seed);
  return dataset;
}

Dataset
RecordingDataset(const std::filesystem::path & file, const RecordingSettings & settings, std::uint64_t seed)
{
  const auto sequence = ReadSequence(file);
  const auto & frames = sequence.frames;
  const auto area = ImagedArea(frames);
  std::vector<size_t> selected;
  const size_t count = std::max(1u, std::min<unsigned>(settings.frames, static_cast<unsigned>(frames.size())));
  for (size_t k = 0; k < count; ++k)
  {
    const size_t index = count == 1 ? 0 : (k * (frames.size() - 1) + (count - 1) / 2) / (count - 1);
    if (selected.empty() || selected.back() != index)
    {
      selected.push_back(index);
    }
  }

  Dataset dataset;
  auto name = file.filename().string();
  dataset.name = name.substr(0, name.find('.'));
  dataset.source = "recording";
  for (size_t k = 0; k < selected.size(); ++k)
  {
    ImageType::Pointer frame = CropAndDownsample(frames[selected[k]], area, settings.size);
    dataset.pixelSpacing = frame->GetSpacing()[0];
    dataset.pairs.push_back(MakeKnownMotionPair(frame, settings.motion, seed + 97 * k));
  }
  const auto size = dataset.pairs.front().fixed->GetLargestPossibleRegion().GetSize();
  dataset.description = "recording " + file.filename().string() + ": " + std::to_string(dataset.pairs.size()) +
                        " frames, imaged area " + std::to_string(area.GetSize(0)) + "x" +
                        std::to_string(area.GetSize(1)) + " px downsampled to " + std::to_string(size[0]) + "x" +
                        std::to_string(size[1]) + ", known smooth fields up to " +
                        std::to_string(settings.motion.maximumDisplacement).substr(0, 4) + " px";
  return dataset;
}

std::vector<std::filesystem::path>
FindRecordings(const std::filesystem::path & folder)
{
  std::vector<std::filesystem::path> files;
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
  {
    return files;
  }
  for (const auto & entry : std::filesystem::directory_iterator(folder, error))
  {
    const auto name = entry.path().filename().string();
    if (entry.is_regular_file() && name.size() > 8 && name.compare(name.size() - 8, 8, ".igs.mha") == 0)
    {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

MetricRegion
EvaluationRegion(const ImageType * grid)
{
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  MetricRegion region;
  region.borderMargin = std::max<unsigned>(4, static_cast<unsigned>(std::min(size[0], size[1]) / 16));
  return region;
}

double
MeanAxialDisplacement(const DisplacementFieldType * field, const MetricRegion & region)
{
  double sum = 0.0;
  size_t count = 0;
  const auto largest = field->GetLargestPossibleRegion();
  for (itk::ImageRegionConstIteratorWithIndex<DisplacementFieldType> it(field, largest); !it.IsAtEnd(); ++it)
  {
    if (InRegion(it.GetIndex(), largest, region))
    {
      sum += it.Get()[1];
      ++count;
    }
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

double
RespirationRate(const std::vector<double> & signal, double frameRate)
{
#ifdef URAFT_BENCHMARK_HAVE_COMPENSATION
  SpectrumParameters parameters;
  parameters.detrend = false; // a sequence of a few breaths: the drift line would eat the breathing itself
  return ComputeSpectrum(signal, frameRate, parameters).Rate();
#else
  // Hann-windowed, zero-padded DFT; the largest in-band local maximum, refined by a parabola through the
  // log-amplitudes around it.
  const size_t n = signal.size();
  if (n < 4 || frameRate <= 0.0)
  {
    return 0.0;
  }
  std::vector<double> window(n);
  double weightSum = 0.0, weightedMean = 0.0;
  for (size_t i = 0; i < n; ++i)
  {
    window[i] = 0.5 * (1.0 - std::cos(2.0 * M_PI * i / (n - 1)));
    weightSum += window[i];
    weightedMean += window[i] * signal[i];
  }
  weightedMean /= weightSum;
  size_t length = 1;
  while (length < 8 * n)
  {
    length *= 2;
  }
  std::vector<double> amplitude(length / 2 + 1);
  for (size_t k = 0; k < amplitude.size(); ++k)
  {
    std::complex<double> sum = 0.0;
    for (size_t i = 0; i < n; ++i)
    {
      sum += window[i] * (signal[i] - weightedMean) * std::polar(1.0, -2.0 * M_PI * k * i / length);
    }
    amplitude[k] = std::abs(sum);
  }
  const double low = 4.0 / 60.0, high = std::min(40.0 / 60.0, 0.49 * frameRate);
  size_t best = 0;
  for (size_t k = 1; k + 1 < amplitude.size(); ++k)
  {
    const double f = k * frameRate / length;
    if (f >= low && f <= high && amplitude[k] >= amplitude[k - 1] && amplitude[k] >= amplitude[k + 1] &&
        (best == 0 || amplitude[k] > amplitude[best]))
    {
      best = k;
    }
  }
  if (best == 0 || amplitude[best] <= 0.0)
  {
    return 0.0;
  }
  double shift = 0.0;
  if (amplitude[best - 1] > 0.0 && amplitude[best + 1] > 0.0)
  {
    const double a = std::log(amplitude[best - 1]), b = std::log(amplitude[best]), c = std::log(amplitude[best + 1]);
    const double denominator = a - 2.0 * b + c;
    shift = denominator != 0.0 ? 0.5 * (a - c) / denominator : 0.0;
  }
  return 60.0 * (best + shift) * frameRate / length;
#endif
}

double
MeanEndPointErrorPixels(const DisplacementFieldType * estimated, const DisplacementFieldType * truth,
                        const MetricRegion & region)
{
  const auto largest = truth->GetLargestPossibleRegion();
  if (estimated->GetLargestPossibleRegion() != largest)
  {
    throw std::invalid_argument("estimated and true fields lie on different grids");
  }
  // p = S^-1 D^T u (direction matrices are orthonormal).
  const auto direction = truth->GetDirection();
  const auto spacing = truth->GetSpacing();
  double sum = 0.0;
  size_t count = 0;
  itk::ImageRegionConstIteratorWithIndex<DisplacementFieldType> t(truth, largest);
  itk::ImageRegionConstIteratorWithIndex<DisplacementFieldType> e(estimated, largest);
  for (; !t.IsAtEnd(); ++t, ++e)
  {
    if (!InRegion(t.GetIndex(), largest, region))
    {
      continue;
    }
    const auto difference = e.Get() - t.Get();
    double squared = 0.0;
    for (unsigned i = 0; i < 2; ++i)
    {
      double component = 0.0;
      for (unsigned j = 0; j < 2; ++j)
      {
        component += direction[j][i] * difference[j];
      }
      component /= spacing[i];
      squared += component * component;
    }
    sum += std::sqrt(squared);
    ++count;
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

} // namespace uraft::benchmark

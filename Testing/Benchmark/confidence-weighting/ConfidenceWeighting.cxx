// The respiration rate and spectral peak of a compensation's fields, with and without weighting by its confidence:
//   ConfidenceWeighting fields.mha confidence.mha frameRate trueRate
// Principal component: every pixel's displacement scaled by its mean confidence over the frames (a weighted PCA).
// Mean axial: each frame's axial displacement averaged with that frame's confidence as weights.
#include "uraftRespiratorySpectrum.h"
#include "uraftSequenceIO.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace uraft;

namespace
{

void
Report(const char * name, const std::vector<double> & signal, double frameRate, double trueRate)
{
  const Spectrum spectrum = ComputeSpectrum(signal, frameRate);
  double sum = 0.0;
  int count = 0;
  for (size_t i = 0; i < spectrum.frequency.size(); ++i)
  {
    if (spectrum.frequency[i] >= spectrum.bandLow && spectrum.frequency[i] <= spectrum.bandHigh)
    {
      sum += spectrum.amplitude[i];
      ++count;
    }
  }
  // The peak over the band's mean amplitude: how clearly the spectrum shows the rate.
  std::printf("%-30s rate %6.2f  error %5.2f  peak / band mean %5.2f\n", name, spectrum.Rate(),
              std::abs(spectrum.Rate() - trueRate), spectrum.peakAmplitude / (sum / std::max(1, count)));
}

} // namespace

int
main(int argc, char ** argv)
{
  if (argc != 5)
  {
    std::fprintf(stderr, "usage: ConfidenceWeighting fields.mha confidence.mha frameRate trueRate\n");
    return EXIT_FAILURE;
  }
  const auto fields = ReadDisplacementFieldSequence(argv[1]);
  const auto confidence = ReadSequence(argv[2]);
  const double frameRate = std::atof(argv[3]), trueRate = std::atof(argv[4]);
  const size_t frames = fields.fields.size();
  const size_t pixels = fields.fields[0]->GetLargestPossibleRegion().GetNumberOfPixels();
  std::vector<double> weight(pixels, 0.0); // mean confidence over the frames but the reference, frame 0
  for (size_t t = 1; t < frames; ++t)
  {
    for (size_t i = 0; i < pixels; ++i)
    {
      weight[i] += confidence.frames[t]->GetBufferPointer()[i] / static_cast<double>(frames - 1);
    }
  }
  DisplacementFieldSequence weighted{ {}, fields.timestamps };
  std::vector<double> axial(frames), weightedAxial(frames);
  for (size_t t = 0; t < frames; ++t)
  {
    auto field = DisplacementFieldType::New();
    field->CopyInformation(fields.fields[t]);
    field->SetRegions(fields.fields[t]->GetLargestPossibleRegion());
    field->Allocate();
    const VectorType * u = fields.fields[t]->GetBufferPointer();
    const float * c = confidence.frames[t]->GetBufferPointer();
    double sum = 0.0, weightedSum = 0.0, weights = 0.0;
    for (size_t i = 0; i < pixels; ++i)
    {
      field->GetBufferPointer()[i] = u[i] * static_cast<float>(weight[i]);
      sum += u[i][1];
      weightedSum += c[i] * u[i][1];
      weights += c[i];
    }
    weighted.fields.push_back(field);
    axial[t] = sum / static_cast<double>(pixels);
    weightedAxial[t] = weights > 0.0 ? weightedSum / weights : 0.0;
  }
  Report("principal component", RespiratorySignal(fields), frameRate, trueRate);
  Report("principal component, weighted", RespiratorySignal(weighted), frameRate, trueRate);
  Report("mean axial", axial, frameRate, trueRate);
  Report("mean axial, weighted", weightedAxial, frameRate, trueRate);
  return EXIT_SUCCESS;
}

// The VTK nodes composed in one demand-driven pipeline on a simulated breathing sequence: frames and their
// ground-truth fields enter as volumes (one slice per frame), a frame and its field are extracted with
// vtkExtractVOI and warped onto the reference, and the temporal FFT of the field volume gives the rate.

#include "vtkURAFTTemporalFFTFilter.h"
#include "vtkURAFTWarpImageFilter.h"

#include "uraftImageSimilarity.h"
#include "uraftMotionCompensation.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSequenceIO.h"
#include "uraftVTKImageConversion.h"

#include <vtkExtractVOI.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkTable.h>
#include <vtkTrivialProducer.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{

using namespace uraft;

TEST(vtkURAFTPipeline, ExtractWarpAndTemporalFFTCompose)
{
  RespiratorySimulationParameters p;
  p.width = 48;
  p.height = 48;
  p.spacing = 0.4;
  p.origin[0] = -9.6;
  p.origin[1] = 1.5;
  p.numberOfFrames = 96;
  p.frameRate = 8.0;
  p.respirationRate = 13.7;
  p.amplitude = 1.5;
  p.cycleVariability = 0.05;
  p.startPhase = 0.0;
  p.tissue = Tissue::Liver;
  p.seed = 5;
  const RespiratorySimulation simulation = SimulateRespiratoryUltrasound(p);

  vtkNew<vtkTrivialProducer> frames;
  frames->SetOutput(ToVTKImage(StackFrames(simulation.sequence).GetPointer()));
  vtkNew<vtkTrivialProducer> fields;
  fields->SetOutput(ToVTKImage(simulation.groundTruth));

  vtkNew<vtkExtractVOI> frame;
  frame->SetInputConnection(frames->GetOutputPort());
  vtkNew<vtkExtractVOI> field;
  field->SetInputConnection(fields->GetOutputPort());
  vtkNew<vtkURAFTWarpImageFilter> warp;
  warp->SetInputConnection(frame->GetOutputPort());
  warp->SetDisplacementFieldConnection(field->GetOutputPort());

  const ImageType * reference = simulation.sequence.frames[0];
  // The frame of deepest breath, and two others.
  int deepest = 1;
  for (int k = 1; k < 96; ++k)
  {
    if (simulation.breathing[k] > simulation.breathing[deepest])
    {
      deepest = k;
    }
  }
  for (const int k : { deepest, 10, 60 })
  {
    frame->SetVOI(0, 47, 0, 47, k, k);
    field->SetVOI(0, 47, 0, 47, k, k);
    warp->Update();
    const ImageType::Pointer warped = ToITKImage(warp->GetOutput());
    // The extracted slice lies at z = t_k; the in-plane geometry is the reference's.
    warped->SetOrigin(reference->GetOrigin());
    const auto expected = WarpFrame(simulation.sequence.frames[k], simulation.groundTruth.fields[k]);
    double largest = 0.0;
    for (std::size_t i = 0; i < 48 * 48; ++i)
    {
      if (expected->GetBufferPointer()[i] != 0.0f && warped->GetBufferPointer()[i] != 0.0f)
      {
        largest = std::max(largest, std::abs(static_cast<double>(expected->GetBufferPointer()[i]) -
                                             warped->GetBufferPointer()[i]));
      }
    }
    EXPECT_LT(largest, 1e-2) << "frame " << k;
    if (k == deepest)
    {
      MetricRegion inner;
      inner.borderMargin = 6;
      EXPECT_GT(NormalizedCrossCorrelation(reference, warped, inner),
                NormalizedCrossCorrelation(reference, simulation.sequence.frames[k], inner) + 0.05);
    }
  }

  vtkNew<vtkURAFTTemporalFFTFilter> fft;
  fft->SetInputConnection(fields->GetOutputPort());
  fft->Update();
  EXPECT_NEAR(fft->GetRespirationRate(), simulation.respirationRate, 0.5);
  EXPECT_GT(fft->GetSpectrumOutput()->GetNumberOfRows(), 0);
  int dims[3];
  fft->GetDominantFrequencyOutput()->GetDimensions(dims);
  EXPECT_EQ(dims[0], 48);
  EXPECT_EQ(dims[1], 48);

  // A changed setting re-executes the node downstream of the same producer.
  const double rate = fft->GetRespirationRate();
  fft->SetFrameRate(4.0);
  fft->Update();
  EXPECT_NEAR(fft->GetRespirationRate(), rate / 2.0, 0.05);
}

} // namespace

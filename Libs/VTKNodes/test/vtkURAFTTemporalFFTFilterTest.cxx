#include "vtkURAFTTemporalFFTFilter.h"

#include "uraftRespiratorySpectrum.h"
#include "uraftVTKImageConversion.h"
#include "uraftVTKNodesTestUtilities.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkTable.h>

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace
{

using namespace uraft;

constexpr double Pi = 3.141592653589793;

/** Fields u_k(x) = s(t_k) m(x), s a sine at `rate` breaths/min, on a rotated anisotropic grid, 8 fps. */
DisplacementFieldSequence Breathing(double rate, std::size_t frames = 120)
{
  const auto grid = test::MakeTestImage(20, 16, 0.25);
  const auto mode = test::MakeTestField(grid, 1.0);
  DisplacementFieldSequence sequence;
  for (std::size_t k = 0; k < frames; ++k)
  {
    const double t = static_cast<double>(k) / 8.0;
    const double s = 1.0 + std::sin(2.0 * Pi * rate / 60.0 * t + 0.4);
    auto field = test::MakeTestField(grid, 0.0);
    for (std::size_t i = 0; i < grid->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
    {
      field->GetBufferPointer()[i] = mode->GetBufferPointer()[i] * static_cast<float>(s);
    }
    sequence.fields.push_back(field);
    sequence.timestamps.push_back(t);
  }
  return sequence;
}

double FieldValue(vtkDataObject * data, const char * name)
{
  vtkDataArray * array = data->GetFieldData()->GetArray(name);
  return array ? array->GetComponent(0, 0) : std::nan("");
}

TEST(vtkURAFTTemporalFFTFilter, FieldSequenceGivesRateSpectrumAndMap)
{
  const auto sequence = Breathing(13.7);
  vtkNew<vtkURAFTTemporalFFTFilter> fft;
  fft->SetInputData(ToVTKImage(sequence));
  fft->Update();

  EXPECT_NEAR(fft->GetRespirationRate(), 13.7, 0.2);
  EXPECT_NEAR(fft->GetDominantFrequency() * 60.0, fft->GetRespirationRate(), 1e-9);

  vtkTable * spectrum = fft->GetSpectrumOutput();
  ASSERT_NE(spectrum, nullptr);
  ASSERT_NE(spectrum->GetColumnByName("Frequency"), nullptr);
  ASSERT_NE(spectrum->GetColumnByName("Rate"), nullptr);
  ASSERT_NE(spectrum->GetColumnByName("Amplitude"), nullptr);
  EXPECT_EQ(spectrum->GetNumberOfRows(), 1024 / 2 + 1);
  EXPECT_NEAR(spectrum->GetValueByName(spectrum->GetNumberOfRows() - 1, "Frequency").ToDouble(), 4.0, 1e-9);
  EXPECT_NEAR(FieldValue(spectrum, "RespirationRate"), fft->GetRespirationRate(), 1e-12);
  EXPECT_GT(FieldValue(spectrum, "PeakAmplitude"), 0.0);

  // The same spectrum as the library's vtkFFT-based analysis of the same signal.
  const Spectrum reference = ComputeSpectrum(RespiratorySignal(sequence), 8.0);
  EXPECT_NEAR(fft->GetRespirationRate(), reference.Rate(), 1e-6);
  for (vtkIdType k = 0; k < spectrum->GetNumberOfRows(); k += 37)
  {
    EXPECT_NEAR(spectrum->GetValueByName(k, "Amplitude").ToDouble(), reference.amplitude[k], 1e-6);
    EXPECT_NEAR(spectrum->GetValueByName(k, "Frequency").ToDouble(), reference.frequency[k], 1e-9);
  }

  // The dominant-frequency map: one slice on the fields' in-plane grid.
  vtkImageData * map = fft->GetDominantFrequencyOutput();
  int dims[3];
  map->GetDimensions(dims);
  EXPECT_EQ(dims[0], 20);
  EXPECT_EQ(dims[1], 16);
  EXPECT_EQ(dims[2], 1);
  EXPECT_NEAR(map->GetSpacing()[0], 0.3, 1e-12);
  EXPECT_NEAR(map->GetSpacing()[1], 0.45, 1e-12);
  EXPECT_NEAR(map->GetOrigin()[0], -12.5, 1e-12);
  EXPECT_NEAR(map->GetDirectionMatrix()->GetElement(1, 0), std::sin(0.25), 1e-12);
  ASSERT_NE(map->GetPointData()->GetArray("DominantFrequency"), nullptr);
  EXPECT_NEAR(map->GetScalarComponentAsDouble(10, 8, 0, 0) * 60.0, 13.7, 0.3);
  EXPECT_NEAR(FieldValue(map, "RespirationRate"), fft->GetRespirationRate(), 1e-12);
}

TEST(vtkURAFTTemporalFFTFilter, TimeSeriesTableInput)
{
  vtkNew<vtkDoubleArray> time;
  time->SetName("Time");
  vtkNew<vtkDoubleArray> other;
  other->SetName("noise");
  vtkNew<vtkDoubleArray> breath;
  breath->SetName("breath");
  for (int i = 0; i < 200; ++i)
  {
    const double t = i / 5.0;
    time->InsertNextValue(t);
    other->InsertNextValue(std::sin(2.0 * Pi * 0.5 * t));
    breath->InsertNextValue(3.0 + 0.1 * t + std::pow(std::sin(Pi * 0.3 * t), 4));
  }
  vtkNew<vtkTable> table;
  table->AddColumn(time);
  table->AddColumn(other);
  table->AddColumn(breath);
  vtkNew<vtkURAFTTemporalFFTFilter> fft;
  fft->SetInputData(table);
  fft->SetSignalColumn("breath");
  fft->Update();
  // sin^4(pi f t) repeats at 2 x 0.15 Hz = 18 breaths/min.
  EXPECT_NEAR(fft->GetRespirationRate(), 18.0, 0.2);
  int extent[6];
  fft->GetDominantFrequencyOutput()->GetExtent(extent);
  EXPECT_LT(extent[1], extent[0]); // no map for a table

  fft->SetSignalColumn(""); // the first non-time column: a 30 breaths/min sine
  fft->Update();
  EXPECT_NEAR(fft->GetRespirationRate(), 30.0, 0.2);

  fft->SetSignalColumn("breath");
  fft->SetFrameRate(10.0); // overrides the time column: everything twice as fast
  fft->Update();
  EXPECT_NEAR(fft->GetRespirationRate(), 36.0, 0.4);
}

TEST(vtkURAFTTemporalFFTFilter, FrameRateBandAndScalarInput)
{
  const auto sequence = Breathing(12.0);
  auto image = ToVTKImage(sequence);
  vtkNew<vtkURAFTTemporalFFTFilter> fft;
  fft->SetInputData(image);
  fft->SetFrameRate(12.0); // the frames were 1/12 s apart after all: 1.5 x faster
  fft->ComputeDominantFrequencyMapOff();
  fft->Update();
  EXPECT_NEAR(fft->GetRespirationRate(), 18.0, 0.2);
  int extent[6];
  fft->GetDominantFrequencyOutput()->GetExtent(extent);
  EXPECT_LT(extent[1], extent[0]);

  // A band that excludes the peak finds the largest in-band value instead, never the peak outside.
  fft->SetMaximumRate(10.0);
  fft->Update();
  EXPECT_LE(fft->GetRespirationRate(), 10.0);

  // One component per pixel: a scalar displacement.
  vtkNew<vtkImageData> scalar;
  scalar->CopyStructure(image);
  scalar->GetFieldData()->ShallowCopy(image->GetFieldData());
  vtkNew<vtkFloatArray> values;
  values->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    values->SetValue(i, static_cast<float>(image->GetPointData()->GetScalars()->GetComponent(i, 1)));
  }
  scalar->GetPointData()->SetScalars(values);
  vtkNew<vtkURAFTTemporalFFTFilter> scalarFFT;
  scalarFFT->SetInputData(scalar);
  scalarFFT->Update();
  EXPECT_NEAR(scalarFFT->GetRespirationRate(), 12.0, 0.2);

  std::ostringstream print;
  scalarFFT->Print(print);
  EXPECT_NE(print.str().find("MaximumRate: 40"), std::string::npos);
  EXPECT_NE(print.str().find("ZeroPaddingFactor: 8"), std::string::npos);
}

TEST(vtkURAFTTemporalFFTFilter, BadInputsReportErrors)
{
  vtkObject::GlobalWarningDisplayOff();
  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> time;
  time->SetName("time");
  time->InsertNextValue(0.0);
  time->InsertNextValue(0.1);
  table->AddColumn(time);
  vtkNew<vtkURAFTTemporalFFTFilter> fft;
  fft->SetInputData(table);
  fft->Update(); // no signal column
  EXPECT_EQ(fft->GetRespirationRate(), 0.0);
  EXPECT_EQ(fft->GetSpectrumOutput()->GetNumberOfColumns(), 0);
  vtkObject::GlobalWarningDisplayOn();
}

} // namespace

#include "vtkURAFTTemporalFFTFilter.h"

#include "uraftRespiratorySpectrum.h"
#include "uraftVTKImageConversion.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTable.h>
#include <vtkTableFFT.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <numeric>
#include <stdexcept>
#include <string>

vtkStandardNewMacro(vtkURAFTTemporalFFTFilter);

namespace
{

bool IsTimeColumn(const char * name)
{
  if (!name)
  {
    return false;
  }
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower == "time";
}

/** Median interval of increasing times, as a rate; 0 if it cannot be measured. */
double RateFromTimes(const std::vector<double> & times)
{
  if (times.size() < 2)
  {
    return 0.0;
  }
  std::vector<double> intervals;
  for (std::size_t i = 1; i < times.size(); ++i)
  {
    intervals.push_back(times[i] - times[i - 1]);
  }
  std::nth_element(intervals.begin(), intervals.begin() + static_cast<std::ptrdiff_t>(intervals.size() / 2),
                   intervals.end());
  const double median = intervals[intervals.size() / 2];
  return median > 0.0 ? 1.0 / median : 0.0;
}

void AddValue(vtkFieldData * data, const char * name, double value)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfValues(1);
  array->SetValue(0, value);
  data->AddArray(array);
}

/** A copy of a 1-component image with its values as the x component of 2-component vectors. */
vtkSmartPointer<vtkImageData> ScalarsAsVectors(vtkImageData * image, vtkDataArray * scalars)
{
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->CopyStructure(image);
  copy->GetFieldData()->ShallowCopy(image->GetFieldData());
  vtkNew<vtkFloatArray> vectors;
  vectors->SetNumberOfComponents(2);
  vectors->SetNumberOfTuples(scalars->GetNumberOfTuples());
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
  {
    vectors->SetTuple2(i, scalars->GetComponent(i, 0), 0.0);
  }
  copy->GetPointData()->SetScalars(vectors);
  return copy;
}

/** A respiratory signal and its sample rate; for an image input, also the fields it came from. */
struct SampledSignal
{
  std::vector<double> signal;
  double rate = 0.0;
  uraft::DisplacementFieldSequence fields;
};

/** The signal of a 2D+t image of fields (or of scalars, taken as axial displacements), resampled uniformly where
 *  its time stamps are not; the rate is `frameRate` when positive, else the time stamps' or the z spacing's. */
SampledSignal SignalOfFields(vtkImageData * image, double frameRate, uraft::RespiratorySignalMethod method)
{
  vtkDataArray * data = image->GetPointData()->GetVectors();
  if (!data)
  {
    data = image->GetPointData()->GetScalars();
  }
  if (!data && image->GetPointData()->GetNumberOfArrays() > 0)
  {
    data = image->GetPointData()->GetArray(0);
  }
  if (!data)
  {
    throw std::runtime_error("the input image has no point data");
  }
  SampledSignal sampled;
  sampled.fields = uraft::ToITKDisplacementFieldSequence(
    data->GetNumberOfComponents() == 1 ? ScalarsAsVectors(image, data).GetPointer() : image);
  sampled.rate = frameRate;
  if (!(sampled.rate > 0.0))
  {
    sampled.rate = RateFromTimes(sampled.fields.timestamps);
  }
  else
  {
    sampled.fields.timestamps.clear(); // an explicit frame rate: the samples are uniform
  }
  if (!(sampled.rate > 0.0))
  {
    throw std::runtime_error("cannot determine the frame rate (set FrameRate, a positive z spacing or Timestamps)");
  }
  sampled.signal = uraft::RespiratorySignal(sampled.fields, method);
  if (sampled.fields.timestamps.size() == sampled.signal.size() &&
      uraft::NeedsUniformResampling(sampled.fields.timestamps, sampled.rate))
  {
    sampled.signal = uraft::ResampleUniformly(sampled.fields.timestamps, sampled.signal, sampled.rate);
  }
  return sampled;
}

/** The signal of a table's column (the first one-component column that is not "time", or `columnName`); the rate
 *  is `frameRate` when positive, else the "time" column's. */
SampledSignal SignalOfTable(vtkTable * table, double frameRate, const std::string & columnName)
{
  vtkDataArray * time = nullptr;
  vtkDataArray * column = nullptr;
  for (vtkIdType c = 0; c < table->GetNumberOfColumns(); ++c)
  {
    auto * array = vtkDataArray::SafeDownCast(table->GetColumn(c));
    if (!array || array->GetNumberOfComponents() != 1)
    {
      continue;
    }
    if (IsTimeColumn(array->GetName()))
    {
      time = array;
    }
    else if (!column && (columnName.empty() || (array->GetName() && columnName == array->GetName())))
    {
      column = array;
    }
  }
  if (!column)
  {
    throw std::runtime_error("the table has no signal column" + (columnName.empty() ? "" : " named " + columnName));
  }
  SampledSignal sampled;
  sampled.rate = frameRate;
  if (!(sampled.rate > 0.0) && time && time->GetNumberOfTuples() > 1)
  {
    std::vector<double> times;
    for (vtkIdType i = 0; i < time->GetNumberOfTuples(); ++i)
    {
      times.push_back(time->GetComponent(i, 0));
    }
    sampled.rate = RateFromTimes(times);
  }
  if (!(sampled.rate > 0.0))
  {
    throw std::runtime_error("cannot determine the sample rate (set FrameRate or give a \"time\" column)");
  }
  for (vtkIdType i = 0; i < column->GetNumberOfTuples(); ++i)
  {
    sampled.signal.push_back(column->GetComponent(i, 0));
  }
  return sampled;
}

/** The amplitude spectrum (mm) of the prepared (detrended, windowed, zero-padded) signal through vtkTableFFT; empty
 *  for fewer than 4 samples. The peak is not searched. */
uraft::Spectrum SpectrumThroughVTK(const std::vector<double> & signal, double rate,
                                   const uraft::SpectrumParameters & parameters)
{
  uraft::Spectrum spectrum;
  spectrum.sampleRate = rate;
  if (signal.size() < 4)
  {
    return spectrum;
  }
  const std::vector<double> prepared = uraft::PrepareSignal(signal, parameters);
  vtkNew<vtkDoubleArray> timeColumn;
  timeColumn->SetName("time");
  vtkNew<vtkDoubleArray> signalColumn;
  signalColumn->SetName("signal");
  timeColumn->SetNumberOfValues(static_cast<vtkIdType>(prepared.size()));
  signalColumn->SetNumberOfValues(static_cast<vtkIdType>(prepared.size()));
  for (std::size_t i = 0; i < prepared.size(); ++i)
  {
    timeColumn->SetValue(static_cast<vtkIdType>(i), static_cast<double>(i) / rate);
    signalColumn->SetValue(static_cast<vtkIdType>(i), prepared[i]);
  }
  vtkNew<vtkTable> series;
  series->AddColumn(timeColumn);
  series->AddColumn(signalColumn);
  vtkNew<vtkTableFFT> fft;
  fft->SetInputData(series);
  fft->OptimizeForRealInputOn();
  fft->CreateFrequencyColumnOn();
  fft->NormalizeOff();
  fft->AverageFftOff();
  fft->SetWindowingFunction(vtkTableFFT::RECTANGULAR); // the Hann window is already applied
  fft->Update();
  vtkTable * transformed = fft->GetOutput();
  vtkDataArray * coefficients = vtkDataArray::SafeDownCast(transformed->GetColumnByName("FFT_signal"));
  if (!coefficients)
  {
    throw std::runtime_error("vtkTableFFT gave no FFT_signal column");
  }
  vtkDataArray * frequencies = vtkDataArray::SafeDownCast(transformed->GetColumnByName("Frequency"));
  const std::vector<double> window = uraft::HannWindow(signal.size());
  const double windowSum = std::accumulate(window.begin(), window.end(), 0.0);
  const vtkIdType bins =
    std::min<vtkIdType>(coefficients->GetNumberOfTuples(), static_cast<vtkIdType>(prepared.size() / 2 + 1));
  for (vtkIdType k = 0; k < bins; ++k)
  {
    const double magnitude = coefficients->GetNumberOfComponents() >= 2
                               ? std::hypot(coefficients->GetComponent(k, 0), coefficients->GetComponent(k, 1))
                               : std::abs(coefficients->GetComponent(k, 0));
    spectrum.amplitude.push_back((k == 0 ? 1.0 : 2.0) * magnitude / windowSum);
    spectrum.frequency.push_back(frequencies && frequencies->GetNumberOfTuples() > k
                                   ? frequencies->GetComponent(k, 0)
                                   : static_cast<double>(k) * rate / static_cast<double>(prepared.size()));
  }
  return spectrum;
}

/** The spectrum as the columns Frequency (Hz), Rate (breaths/min) and Amplitude (mm). */
void FillSpectrumTable(const uraft::Spectrum & spectrum, vtkTable * table)
{
  vtkNew<vtkDoubleArray> frequency;
  frequency->SetName("Frequency");
  vtkNew<vtkDoubleArray> breaths;
  breaths->SetName("Rate");
  vtkNew<vtkDoubleArray> amplitude;
  amplitude->SetName("Amplitude");
  for (std::size_t k = 0; k < spectrum.frequency.size(); ++k)
  {
    frequency->InsertNextValue(spectrum.frequency[k]);
    breaths->InsertNextValue(60.0 * spectrum.frequency[k]);
    amplitude->InsertNextValue(spectrum.amplitude[k]);
  }
  table->AddColumn(frequency);
  table->AddColumn(breaths);
  table->AddColumn(amplitude);
}

} // namespace

vtkURAFTTemporalFFTFilter::vtkURAFTTemporalFFTFilter()
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(2);
}

void vtkURAFTTemporalFFTFilter::SetSignalColumn(const std::string & name)
{
  if (name != this->SignalColumn)
  {
    this->SignalColumn = name;
    this->Modified();
  }
}

vtkImageData * vtkURAFTTemporalFFTFilter::GetDominantFrequencyOutput()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(0));
}

vtkTable * vtkURAFTTemporalFFTFilter::GetSpectrumOutput()
{
  return vtkTable::SafeDownCast(this->GetOutputDataObject(1));
}

int vtkURAFTTemporalFFTFilter::FillInputPortInformation(int, vtkInformation * info)
{
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkTable");
  return 1;
}

int vtkURAFTTemporalFFTFilter::FillOutputPortInformation(int port, vtkInformation * info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkImageData" : "vtkTable");
  return 1;
}

int vtkURAFTTemporalFFTFilter::RequestInformation(vtkInformation *, vtkInformationVector ** inputVector,
                                                  vtkInformationVector * outputVector)
{
  vtkInformation * inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation * outInfo = outputVector->GetInformationObject(0);
  int extent[6] = { 0, -1, 0, -1, 0, -1 };
  double spacing[3] = { 1.0, 1.0, 1.0 };
  double origin[3] = { 0.0, 0.0, 0.0 };
  double direction[9] = { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
  const bool image = inInfo && vtkImageData::SafeDownCast(inInfo->Get(vtkDataObject::DATA_OBJECT())) &&
                     inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT());
  if (image && this->ComputeDominantFrequencyMap)
  {
    int inExtent[6];
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), inExtent);
    std::copy(inExtent, inExtent + 4, extent);
    extent[4] = extent[5] = 0;
    double inSpacing[3] = { 1.0, 1.0, 1.0 };
    double inOrigin[3] = { 0.0, 0.0, 0.0 };
    double inDirection[9] = { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
    if (inInfo->Has(vtkDataObject::SPACING()))
    {
      inInfo->Get(vtkDataObject::SPACING(), inSpacing);
    }
    if (inInfo->Has(vtkDataObject::ORIGIN()))
    {
      inInfo->Get(vtkDataObject::ORIGIN(), inOrigin);
    }
    if (inInfo->Has(vtkDataObject::DIRECTION()))
    {
      inInfo->Get(vtkDataObject::DIRECTION(), inDirection);
    }
    spacing[0] = inSpacing[0];
    spacing[1] = inSpacing[1];
    origin[0] = inOrigin[0];
    origin[1] = inOrigin[1];
    direction[0] = inDirection[0];
    direction[1] = inDirection[1];
    direction[3] = inDirection[3];
    direction[4] = inDirection[4];
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  outInfo->Set(vtkDataObject::DIRECTION(), direction, 9);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 1);
  return 1;
}

int vtkURAFTTemporalFFTFilter::RequestUpdateExtent(vtkInformation *, vtkInformationVector ** inputVector,
                                                   vtkInformationVector *)
{
  // Every frame and every pixel: the spectrum needs the whole sequence.
  vtkInformation * inInfo = inputVector[0]->GetInformationObject(0);
  if (inInfo && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    int extent[6];
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent, 6);
  }
  return 1;
}

int vtkURAFTTemporalFFTFilter::RequestData(vtkInformation *, vtkInformationVector ** inputVector,
                                           vtkInformationVector * outputVector)
{
  vtkDataObject * input = vtkDataObject::GetData(inputVector[0]);
  vtkImageData * mapOutput = vtkImageData::GetData(outputVector, 0);
  vtkTable * spectrumOutput = vtkTable::GetData(outputVector, 1);
  if (!input || !mapOutput || !spectrumOutput)
  {
    vtkErrorMacro("missing input or output");
    return 0;
  }
  this->RespirationRate = 0.0;
  this->DominantFrequency = 0.0;
  mapOutput->Initialize();
  spectrumOutput->Initialize();

  uraft::SpectrumParameters parameters;
  parameters.minimumRate = this->MinimumRate;
  parameters.maximumRate = this->MaximumRate;
  parameters.zeroPaddingFactor = static_cast<unsigned int>(this->ZeroPaddingFactor);
  try
  {
    // Read the signal, transform it, find its peak, write the outputs.
    SampledSignal sampled;
    if (auto * image = vtkImageData::SafeDownCast(input))
    {
      sampled = SignalOfFields(image, this->FrameRate,
                               this->SignalMethod == MeanAxial ? uraft::RespiratorySignalMethod::MeanAxial
                                                               : uraft::RespiratorySignalMethod::PrincipalComponent);
    }
    else if (auto * table = vtkTable::SafeDownCast(input))
    {
      sampled = SignalOfTable(table, this->FrameRate, this->SignalColumn);
    }
    else
    {
      throw std::runtime_error("the input must be a vtkImageData or a vtkTable");
    }

    uraft::Spectrum spectrum = SpectrumThroughVTK(sampled.signal, sampled.rate, parameters);
    const auto [low, high] = uraft::RespiratoryBand(sampled.rate, parameters);
    uraft::FindSpectralPeak(spectrum, low, high);
    this->RespirationRate = spectrum.Rate();
    this->DominantFrequency = spectrum.peakFound ? spectrum.peakFrequency : 0.0;

    FillSpectrumTable(spectrum, spectrumOutput);
    if (this->ComputeDominantFrequencyMap && !sampled.fields.fields.empty())
    {
      vtkSmartPointer<vtkImageData> map =
        uraft::ToVTKImage(uraft::DominantFrequencyMap(sampled.fields, sampled.rate, parameters).GetPointer());
      map->GetPointData()->GetScalars()->SetName("DominantFrequency");
      mapOutput->ShallowCopy(map);
    }
    for (vtkFieldData * data : { spectrumOutput->GetFieldData(), mapOutput->GetFieldData() })
    {
      AddValue(data, "RespirationRate", this->RespirationRate);
      AddValue(data, "DominantFrequency", this->DominantFrequency);
      AddValue(data, "PeakAmplitude", spectrum.peakFound ? spectrum.peakAmplitude : 0.0);
    }
  }
  catch (const std::exception & error)
  {
    vtkErrorMacro(<< error.what());
    return 0;
  }
  return 1;
}

void vtkURAFTTemporalFFTFilter::PrintSelf(ostream & os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FrameRate: " << this->FrameRate << "\n";
  os << indent << "MinimumRate: " << this->MinimumRate << "\n";
  os << indent << "MaximumRate: " << this->MaximumRate << "\n";
  os << indent << "ZeroPaddingFactor: " << this->ZeroPaddingFactor << "\n";
  os << indent << "SignalMethod: " << (this->SignalMethod == MeanAxial ? "MeanAxial" : "PrincipalComponent") << "\n";
  os << indent << "ComputeDominantFrequencyMap: " << this->ComputeDominantFrequencyMap << "\n";
  os << indent << "SignalColumn: " << (this->SignalColumn.empty() ? "(first)" : this->SignalColumn) << "\n";
  os << indent << "RespirationRate: " << this->RespirationRate << "\n";
  os << indent << "DominantFrequency: " << this->DominantFrequency << "\n";
}

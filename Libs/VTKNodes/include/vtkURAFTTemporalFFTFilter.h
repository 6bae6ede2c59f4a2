/**
 * @class   vtkURAFTTemporalFFTFilter
 * @brief   Temporal spectrum of respiratory motion: spectrum table, dominant-frequency map, respiration rate.
 *
 * Input (port 0) is either
 *  - a displacement-field sequence: a vtkImageData with one slice per frame along z and 2- or 3-component vectors
 *    (mm) as point data (active vectors, else active scalars, else the first array); 1-component data is taken as
 *    a displacement along x. The frame interval is the z spacing unless the field data holds a "Timestamps" array
 *    or FrameRate is set; or
 *  - a time series as a vtkTable: a "time" column (s, evenly spaced) and the signal in the column SignalColumn
 *    (default: the first numeric column that is not "time").
 *
 * The sequence is reduced to one respiratory signal (the first principal component of the fields over time, or
 * the mean axial displacement), detrended, Hann-windowed and zero-padded, and its spectrum computed by
 * vtkTableFFT. The respiratory peak is searched in the physiological band [MinimumRate, MaximumRate] breaths/min,
 * clamped below the Nyquist frequency, and refined by quadratic interpolation.
 *
 * Outputs:
 *  - port 0, vtkImageData: per-pixel dominant frequency (Hz) of the motion on the input's in-plane grid (one slice,
 *    array "DominantFrequency"), computed with vtkFFT; empty for a table input or when
 *    ComputeDominantFrequencyMap is off;
 *  - port 1, vtkTable: columns "Frequency" (Hz), "Rate" (breaths/min) and "Amplitude" (signal units, mm).
 * Both carry field data "RespirationRate" (breaths/min, 0 when no peak was found), "DominantFrequency" (Hz) and
 * "PeakAmplitude".
 */
#ifndef vtkURAFTTemporalFFTFilter_h
#define vtkURAFTTemporalFFTFilter_h

#include <vtkImageAlgorithm.h>

#include <string>

class vtkTable;

class vtkURAFTTemporalFFTFilter : public vtkImageAlgorithm
{
public:
  static vtkURAFTTemporalFFTFilter * New();
  vtkTypeMacro(vtkURAFTTemporalFFTFilter, vtkImageAlgorithm)
  void PrintSelf(ostream & os, vtkIndent indent) override;

  /** Frames per second; <= 0 (default) takes it from the input's time stamps, z spacing or "time" column. */
  vtkSetMacro(FrameRate, double);
  vtkGetMacro(FrameRate, double);

  /** Physiological band, breaths per minute (default 4 to 40). */
  vtkSetClampMacro(MinimumRate, double, 0.0, 1e6);
  vtkGetMacro(MinimumRate, double);
  vtkSetClampMacro(MaximumRate, double, 0.0, 1e6);
  vtkGetMacro(MaximumRate, double);

  /** FFT length: the power of two of at least this many times the number of frames (default 8). */
  vtkSetClampMacro(ZeroPaddingFactor, int, 1, 64);
  vtkGetMacro(ZeroPaddingFactor, int);

  enum SignalMethods
  {
    PrincipalComponent = 0,
    MeanAxial = 1
  };
  /** How a field sequence becomes one signal (default PrincipalComponent). */
  vtkSetClampMacro(SignalMethod, int, PrincipalComponent, MeanAxial);
  vtkGetMacro(SignalMethod, int);

  /** Per-pixel dominant frequency map on output port 0 (default on). */
  vtkSetMacro(ComputeDominantFrequencyMap, bool);
  vtkGetMacro(ComputeDominantFrequencyMap, bool);
  vtkBooleanMacro(ComputeDominantFrequencyMap, bool);

  /** Signal column of a table input; empty: the first numeric column that is not "time". */
  void SetSignalColumn(const std::string & name);
  const std::string & GetSignalColumn() const { return this->SignalColumn; }

  /** Results of the last update. */
  vtkGetMacro(RespirationRate, double);
  vtkGetMacro(DominantFrequency, double);

  vtkImageData * GetDominantFrequencyOutput();
  vtkTable * GetSpectrumOutput();

protected:
  vtkURAFTTemporalFFTFilter();
  ~vtkURAFTTemporalFFTFilter() override = default;

  int FillInputPortInformation(int port, vtkInformation * info) override;
  int FillOutputPortInformation(int port, vtkInformation * info) override;
  int RequestInformation(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;
  int RequestUpdateExtent(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;
  int RequestData(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;

  double FrameRate = 0.0;
  double MinimumRate = 4.0;
  double MaximumRate = 40.0;
  int ZeroPaddingFactor = 8;
  int SignalMethod = PrincipalComponent;
  bool ComputeDominantFrequencyMap = true;
  std::string SignalColumn;
  double RespirationRate = 0.0;
  double DominantFrequency = 0.0;

private:
  vtkURAFTTemporalFFTFilter(const vtkURAFTTemporalFFTFilter &) = delete;
  void operator=(const vtkURAFTTemporalFFTFilter &) = delete;
};

#endif

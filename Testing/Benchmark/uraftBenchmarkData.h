#ifndef uraftBenchmarkData_h
#define uraftBenchmarkData_h

#include "uraftImageTypes.h"
#include "uraftKnownMotionPair.h"
#include "uraftMetricRegion.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace uraft::benchmark
{

/** One registration with its exact answer. */
using RegistrationPair = KnownMotionPair;

/** Pairs registered by every method, with what the metrics need. */
struct Dataset
{
  std::string name;   ///< "lung", "liver", or the recording's file name without extension
  std::string source; ///< "simulated" or "recording"
  std::vector<RegistrationPair> pairs;
  /** The pairs are the frames 1..n-1 of one sequence registered to its frame 0, in time order: methods may start
   *  each frame from the previous field, and the respiration rate is measured. */
  bool sequence = false;
  double frameRate = 0.0;       ///< Hz (sequences)
  double trueRate = 0.0;        ///< breaths/min of the simulation (sequences)
  double truthSignalRate = 0.0; ///< breaths/min the rate estimator finds in the ground-truth fields
  double pixelSpacing = 1.0;    ///< mm, isotropic
  std::string description;      ///< one line for the report
};

struct SimulationSettings
{
  unsigned size = 256;
  double spacing = 0.2; ///< mm
  unsigned frames = 40;
  double frameRate = 8.0;
  double outOfPlane = 0.1;
};

/** SimulateRespiratoryUltrasound of `tissue` ("lung" or "liver"), every frame paired with frame 0. */
Dataset SimulatedDataset(const std::string & tissue, const SimulationSettings & settings, std::uint64_t seed);

struct RecordingSettings
{
  unsigned size = 256;               ///< pixels of the longer side after cropping and downsampling
  unsigned frames = 8;               ///< frames taken (evenly spread over the recording)
  KnownMotionOptions motion;        ///< how each frame becomes a pair
};

/** A PLUS recording's frames cropped to the imaged area and downsampled; each frame, warped by a known
 *  SmoothRandomDeformation, is the fixed image of a pair whose moving image is the frame itself with multiplicative
 *  speckle noise and a gain change. */
Dataset RecordingDataset(const std::filesystem::path & file, const RecordingSettings & settings, std::uint64_t seed);

/** The *.igs.mha files of a folder, sorted; empty when the folder does not exist. */
std::vector<std::filesystem::path> FindRecordings(const std::filesystem::path & folder);

/** The pixels the metrics are evaluated on (all but a border, where motion leaves the view). */
MetricRegion EvaluationRegion(const ImageType * grid);

/** Spatial mean of the axial (image axis 1) displacement over the region, mm. */
double MeanAxialDisplacement(const DisplacementFieldType * field, const MetricRegion & region);

/** Respiration rate (breaths/min) of a signal sampled at `frameRate` Hz: the FFT peak in the physiological band,
 *  refined by interpolation; 0 when none is found. */
double RespirationRate(const std::vector<double> & signal, double frameRate);

/** Mean end-point error in pixels: ||(D S)^-1 (u_est - u_true)|| averaged over the region. */
double MeanEndPointErrorPixels(const DisplacementFieldType * estimated, const DisplacementFieldType * truth,
                               const MetricRegion & region);

} // namespace uraft::benchmark

#endif

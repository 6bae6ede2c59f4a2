#ifndef uraftMotionCompensation_h
#define uraftMotionCompensation_h

#include "uraftFrameSource.h"
#include "uraftFrameWarp.h"
#include "uraftImageTypes.h"
#include "uraftMetricRegion.h"
#include "uraftRegistrationMethods.h"
#include "uraftRespiratorySpectrum.h"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace uraft
{

/** Settings of the respiratory motion compensation of a 2D+t sequence. */
struct CompensationParameters
{
  /** The registration method, a key of RegistrationMethods(): created once (CreateRegistrationMethod) for the
   *  registration and the residual registration. */
  std::string method = "uraft";
  /** The methods' settings. Their uraft.threads are also the threads the frames are registered on; U-RAFT frames
   *  started from a neighbour's field run its warmStartIterations. */
  RegistrationMethodSettings registration;
  /** Index of the frame every other frame is registered to. */
  std::size_t referenceFrame = 0;

  /** Frames registered at once, each by a copy of the method (RegistrationMethod::Clone) on
   *  registration.uraft.threads / parallelFrames threads (at least one). The frames, in the order below, are split
   *  into this many consecutive runs, one per thread; the first frame of each run starts from zero. 0 (the
   *  default): as many as the method suits (RegistrationMethod::ConcurrentFrames: one per CPU thread for U-RAFT, up
   *  to 8; one at a time for the others, which spread each frame over their threads). */
  unsigned int parallelFrames = 0;
  /** Start each frame's registration from the previous frame's field (the neighbour on the reference's side; not
   *  for the first frame of each run, see parallelFrames): respiratory motion changes little between frames, so this
   *  speeds up convergence and avoids local minima. */
  bool warmStart = true;
  /** Register each compensated frame to the reference again to measure the residual motion. */
  bool computeResidual = true;
  /** The per-pixel confidence of every frame's field (RegistrationConfidence: a registration of the swapped pair,
   *  which doubles the registration's work). */
  bool computeConfidence = false;
  /** The confidence model that estimates it (ConfidenceEstimator::Learned); empty: the shipped one. */
  std::filesystem::path confidenceModel;
  /** Compute CompensationMeasures::dominantFrequencyMap (FrequencyMapAccumulator: running transforms of every
   *  pixel, up to 256 MB); the rate and the sequence's spectrum are computed either way. */
  bool computeFrequencyMap = true;
  /** Pixels over which mean displacements and the respiratory signal are computed. */
  MetricRegion region;
  SpectrumParameters spectrum;
  RespiratorySignalMethod signalMethod = RespiratorySignalMethod::PrincipalComponent;
  /** Point (mm, physical) whose displacement is followed through the sequence; unset: the image centre. */
  std::optional<itk::Point<double, 2>> trackPoint;
  /** Frames per second of the analysis; <= 0: the sequence's (FrameRate of its time stamps). */
  double frameRate = 0.0;
};

/** Progress of CompensateRespiratoryMotion, reported after every registered frame. */
struct CompensationProgress
{
  enum class Stage
  {
    Registration, ///< registering the frames to the reference
    Residual,     ///< registering the compensated frames to the reference
    Analysis      ///< statistics and spectra
  };
  Stage stage = Stage::Registration;
  std::size_t framesDone = 0;   ///< frames finished in this stage
  std::size_t framesTotal = 0;  ///< frames of this stage
  double fraction = 0.0;        ///< overall progress in [0, 1]
};
using CompensationProgressCallback = std::function<void(const CompensationProgress &)>;

/** Registers every frame to the reference frame: field i (on the reference grid, mm) satisfies
 *  reference(x) ~ frame_i(x + u_i(x)); u_ref = 0. Frames are processed outward from the reference (after it, then
 *  before it), in parameters.parallelFrames runs at once; with warmStart each frame but the first of its run starts
 *  from its neighbour's field. `callback(done, total)` runs after every frame, from the registering threads, one
 *  call at a time. Throws std::invalid_argument for an empty sequence or a reference frame out of range,
 *  std::runtime_error (or itk::ExceptionObject) from the registration. */
DisplacementFieldSequence RegisterSequence(const ImageSequence & sequence, const CompensationParameters & parameters,
                                           const std::function<void(std::size_t, std::size_t)> & callback = {});
/** The same with a method already created, for several sequences (parameters.method and registration unused). */
DisplacementFieldSequence RegisterSequence(const ImageSequence & sequence, RegistrationMethod & method,
                                           const CompensationParameters & parameters,
                                           const std::function<void(std::size_t, std::size_t)> & callback = {});

/** Every frame warped with its field: the motion-compensated sequence, on the fields' grid, same time stamps. */
ImageSequence WarpSequence(const ImageSequence & sequence, const DisplacementFieldSequence & fields);

/** Mean of ||u_i(x)|| over the region, for every field. */
std::vector<double> MeanDisplacementPerFrame(const DisplacementFieldSequence & fields, const MetricRegion & region = {});

/** ||u_i(p)|| at a physical point p (linear interpolation of the field), for every field. Throws
 *  std::invalid_argument when p lies outside the fields' grid. */
std::vector<double> PointDisplacementCurve(const DisplacementFieldSequence & fields, const itk::Point<double, 2> & point);

/** The physical centre of a grid. */
itk::Point<double, 2> GridCentre(const itk::ImageBase<2> * grid);

/** Mean displacement before and after compensation, as in the paper's table. */
struct MotionReduction
{
  double before = 0.0;           ///< mm, mean over the frames (the reference excluded) of the mean ||u_i||
  double after = 0.0;            ///< mm, the same for the residual fields
  double reductionPercent = 0.0; ///< 100 (1 - after / before); 0 when before is 0
};

/** Mean over the frames other than `referenceFrame` of per-frame values. */
double MeanOverFrames(const std::vector<double> & perFrame, std::size_t referenceFrame);

/** The frame a report shows: the one (other than the reference) with the largest mean displacement. */
struct LargestMotionFrame
{
  std::size_t index = 0;
  ImageType::ConstPointer reference;
  ImageType::ConstPointer original;
  ImageType::ConstPointer compensated;
  ImageType::ConstPointer confidence; ///< null unless computeConfidence
};

/** Everything a compensation measures, without the sequences it produces. */
struct CompensationMeasures
{
  std::vector<double> timestamps;             ///< s, of the input frames
  std::vector<double> meanDisplacementBefore; ///< per frame, mm
  std::vector<double> meanDisplacementAfter;  ///< per frame, mm (empty without residual)
  MotionReduction reduction;

  double frameRate = 0.0;                   ///< Hz, of the analysis
  std::vector<double> respiratorySignal;    ///< per frame (before compensation), mm
  Spectrum spectrum;                        ///< of the respiratory signal (resampled uniformly if needed)
  double respirationRate = 0.0;             ///< breaths/min, 0 when not measurable
  double dominantFrequency = 0.0;           ///< Hz, 0 when not measurable
  ImageType::Pointer dominantFrequencyMap;  ///< Hz per pixel, reference grid (null unless computeFrequencyMap)

  std::vector<double> meanConfidence;       ///< per frame, over the region (empty unless computeConfidence)

  itk::Point<double, 2> trackPoint;         ///< mm
  std::vector<double> trackedBefore;        ///< ||u_i(p)||, mm
  std::vector<double> trackedAfter;         ///< ||r_i(p)|| of the residual fields, mm (empty without residual)

  LargestMotionFrame largestMotion;
};

/** Everything CompensateRespiratoryMotion measures and produces, in memory. */
struct CompensationResult : CompensationMeasures
{
  DisplacementFieldSequence fields;         ///< u_i, reference grid, mm
  ImageSequence compensated;                ///< frame_i warped by u_i onto the reference
  DisplacementFieldSequence residualFields; ///< compensated frames registered to the reference (if computed)
  ImageSequence confidence;                 ///< per frame, in [0, 1], reference grid (empty unless computeConfidence)
};

/** One frame's results, handed on as soon as they are computed. */
struct CompensatedFrame
{
  std::size_t index = 0;
  ImageType::ConstPointer original;
  DisplacementFieldType::Pointer field;         ///< u_i, reference grid, mm
  ImageType::Pointer compensated;               ///< frame_i warped by u_i
  ImageType::Pointer confidence;                ///< null unless computeConfidence
  DisplacementFieldType::Pointer residualField; ///< null unless computeResidual
};
/** Receives every frame's results, in any order, one call at a time. */
using CompensatedFrameSink = std::function<void(const CompensatedFrame &)>;

/** Throws std::invalid_argument when `point` (mm, physical) lies outside `image`, where nothing on its grid can be
 *  interpolated: the check of a tracked point. */
void CheckPointInside(const ImageType * image, const itk::Point<double, 2> & point);

/** Throws std::invalid_argument for what CompensateRespiratoryMotion cannot use: fewer than two frames, a reference
 *  frame out of range, time stamps that are not one per frame or give no positive frame rate (unless
 *  parameters.frameRate is set), a tracked point outside the reference frame. Reads the reference frame and
 *  registers nothing, so that a caller can check before costly work of its own. */
void CheckCompensationInput(const FrameSource & source, const CompensationParameters & parameters);

/** The whole respiratory motion compensation of a 2D+t sequence: registration of every frame to the reference,
 *  warping, residual registration, mean displacements before/after, respiratory signal and spectrum (rate in the
 *  physiological band), per-pixel dominant frequency and the displacement of the tracked point. Streams: each frame
 *  is read, registered (in the runs and order of RegisterSequence), warped, measured and handed to `sink`, and
 *  only the analysis's running sums (RespiratorySignalAccumulator, FrequencyMapAccumulator) outlive it, so that the
 *  memory does not grow with the sequence. Throws std::invalid_argument for frames on different grids and, before
 *  any registration, for what CheckCompensationInput refuses. */
CompensationMeasures CompensateRespiratoryMotion(const FrameSource & source, const CompensationParameters & parameters,
                                                 const CompensatedFrameSink & sink,
                                                 const CompensationProgressCallback & callback = {});

/** The same for a sequence in memory, with every frame's results kept. */
CompensationResult CompensateRespiratoryMotion(const ImageSequence & sequence, const CompensationParameters & parameters,
                                               const CompensationProgressCallback & callback = {});

} // namespace uraft

#endif

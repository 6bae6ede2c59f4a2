#include "uraftMotionCompensation.h"

#include "uraftConfidenceEstimator.h"
#include "uraftFlowEstimator.h"
#include "uraftFrameRate.h"
#include "uraftFrequencyMapAccumulator.h"
#include "uraftImageIO.h"
#include "uraftRegistrationMetrics.h"
#include "uraftRespiratorySignalAccumulator.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkMultiThreaderBase.h"
#include "itkVectorLinearInterpolateImageFunction.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace uraft
{

namespace
{

DisplacementFieldType::Pointer ZeroField(const itk::ImageBase<2> * grid)
{
  auto field = DisplacementFieldType::New();
  field->CopyInformation(grid);
  field->SetRegions(grid->GetLargestPossibleRegion());
  field->Allocate();
  field->FillBuffer(VectorType(0.0f));
  return field;
}

int AvailableThreads(const CompensationParameters & parameters)
{
  const int threads = parameters.registration.uraft.threads;
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::size_t ParallelFrames(const CompensationParameters & parameters, const RegistrationMethod & method)
{
  return parameters.parallelFrames > 0 ? parameters.parallelFrames
                                       : method.ConcurrentFrames(parameters.registration.uraft.threads);
}

/** LibTorch's intra-op thread count for a scope (threads started in it take this count), restored after it. */
class LibTorchThreadsScope
{
public:
  explicit LibTorchThreadsScope(int threads)
    : m_Previous(at::get_num_threads())
  {
    SetNumberOfThreads(threads);
  }
  ~LibTorchThreadsScope() { SetNumberOfThreads(m_Previous); }
  LibTorchThreadsScope(const LibTorchThreadsScope &) = delete;
  LibTorchThreadsScope & operator=(const LibTorchThreadsScope &) = delete;

private:
  int m_Previous;
};

/** Runs task(0) .. task(count - 1), each on a thread of its own, waits for all of them and rethrows the first
 *  task's failure. Should starting a later thread throw, the futures' destructors still wait for the started ones. */
template <typename Task>
void RunConcurrently(std::size_t count, const Task & task)
{
  std::vector<std::future<void>> running;
  for (std::size_t index = 0; index < count; ++index)
  {
    running.push_back(std::async(std::launch::async, [&task, index] { task(index); }));
  }
  for (auto & future : running)
  {
    future.wait();
  }
  for (auto & future : running)
  {
    future.get();
  }
}

/** Refuses a sequence of no frame, and a reference frame outside it. */
void CheckReferenceFrame(std::size_t frames, std::size_t referenceFrame)
{
  if (frames == 0)
  {
    throw std::invalid_argument("the sequence has no frame");
  }
  if (referenceFrame >= frames)
  {
    throw std::invalid_argument("reference frame " + std::to_string(referenceFrame) + " is out of range (the sequence has " +
                                std::to_string(frames) + " frames, 0 to " + std::to_string(frames - 1) + ")");
  }
}

void CheckSequence(const ImageSequence & sequence, std::size_t referenceFrame)
{
  for (const auto & frame : sequence.frames)
  {
    if (!frame)
    {
      throw std::invalid_argument("the sequence holds an empty frame");
    }
  }
  CheckReferenceFrame(sequence.frames.size(), referenceFrame);
}

/** A frame registered by one of RegisterInRuns's runs, on that run's thread, with that run's copy of the method. */
using RegisteredFrame = std::function<void(std::size_t index, const ImageType * frame,
                                           const DisplacementFieldType::Pointer & field, RegistrationMethod & runMethod)>;

/** Registers every frame but the reference to it, outward from the reference (after it, then before it), so that
 *  each frame's neighbour towards the reference is registered before it; in ParallelFrames runs at once, run r the
 *  frames order[r * size / runs, (r + 1) * size / runs), each but the first from its predecessor's field (with
 *  warmStart). Hands every field to `registered` on its run's thread; a failure stops the other runs after their
 *  current frame and reaches the caller. Only each run's last field is kept. */
void RegisterInRuns(const FrameSource & source, RegistrationMethod & method, const CompensationParameters & parameters,
                    const RegisteredFrame & registered)
{
  const std::size_t n = source.NumberOfFrames();
  const std::size_t ref = parameters.referenceFrame;
  const ImageType::ConstPointer reference = source.Frame(ref);

  std::vector<std::size_t> order;
  for (std::size_t i = ref + 1; i < n; ++i)
  {
    order.push_back(i);
  }
  for (std::size_t i = ref; i-- > 0;)
  {
    order.push_back(i);
  }
  if (order.empty())
  {
    return;
  }

  const std::size_t runs = std::max<std::size_t>(1, std::min(order.size(), ParallelFrames(parameters, method)));
  std::atomic<bool> failed{ false };
  auto registerRun = [&](RegistrationMethod & runMethod, std::size_t run) {
    const std::size_t begin = run * order.size() / runs;
    const std::size_t end = (run + 1) * order.size() / runs;
    DisplacementFieldType::Pointer previous;
    for (std::size_t k = begin; k < end && !failed; ++k)
    {
      const std::size_t i = order[k];
      const std::size_t neighbour = i > ref ? i - 1 : i + 1;
      const bool warm = parameters.warmStart && k > begin && order[k - 1] == neighbour;
      const ImageType::ConstPointer frame = source.Frame(i);
      DisplacementFieldType::Pointer field = runMethod.Register(reference, frame, warm ? previous.GetPointer() : nullptr);
      registered(i, frame, field, runMethod);
      previous = field;
    }
  };
  if (runs <= 1)
  {
    registerRun(method, 0);
    return;
  }

  const int threadsPerRun = std::max(1, AvailableThreads(parameters) / static_cast<int>(runs));
  const LibTorchThreadsScope threads(threadsPerRun);
  std::vector<std::unique_ptr<RegistrationMethod>> runMethods;
  for (std::size_t run = 0; run < runs; ++run)
  {
    runMethods.push_back(method.Clone(threadsPerRun));
  }
  RunConcurrently(runs, [&](std::size_t run) {
    try
    {
      registerRun(*runMethods[run], run);
    }
    catch (...)
    {
      failed = true; // the other runs stop after their current frame
      throw;
    }
  });
}

} // namespace

DisplacementFieldSequence RegisterSequence(const ImageSequence & sequence, const CompensationParameters & parameters,
                                           const std::function<void(std::size_t, std::size_t)> & callback)
{
  CheckSequence(sequence, parameters.referenceFrame);
  const auto method = CreateRegistrationMethod(parameters.method, parameters.registration);
  return RegisterSequence(sequence, *method, parameters, callback);
}

DisplacementFieldSequence RegisterSequence(const ImageSequence & sequence, RegistrationMethod & method,
                                           const CompensationParameters & parameters,
                                           const std::function<void(std::size_t, std::size_t)> & callback)
{
  CheckSequence(sequence, parameters.referenceFrame);
  DisplacementFieldSequence result;
  result.fields.resize(sequence.frames.size());
  result.timestamps = sequence.timestamps;
  result.fields[parameters.referenceFrame] = ZeroField(sequence.frames[parameters.referenceFrame]);
  std::mutex lock;
  std::size_t done = 0;
  RegisterInRuns(InMemoryFrameSource(sequence), method, parameters,
                 [&](std::size_t index, const ImageType *, const DisplacementFieldType::Pointer & field,
                     RegistrationMethod &) {
                   result.fields[index] = field;
                   if (callback)
                   {
                     const std::lock_guard<std::mutex> guard(lock);
                     callback(++done, sequence.frames.size() - 1);
                   }
                 });
  return result;
}

ImageSequence WarpSequence(const ImageSequence & sequence, const DisplacementFieldSequence & fields)
{
  if (sequence.frames.size() != fields.fields.size())
  {
    throw std::invalid_argument("WarpSequence needs one displacement field per frame");
  }
  ImageSequence result;
  result.timestamps = sequence.timestamps;
  result.frames.resize(sequence.frames.size());
  // Frames on ITK's threads, each frame in one piece: a frame is too small for its division to pay.
  const std::size_t threads = std::max<std::size_t>(1, itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads());
  const std::size_t runs = std::max<std::size_t>(1, std::min(threads, sequence.frames.size()));
  RunConcurrently(runs, [&](std::size_t run) {
    for (std::size_t i = run; i < sequence.frames.size(); i += runs)
    {
      result.frames[i] = WarpFrame(sequence.frames[i], fields.fields[i], 1);
    }
  });
  return result;
}

std::vector<double> MeanDisplacementPerFrame(const DisplacementFieldSequence & fields, const MetricRegion & region)
{
  std::vector<double> means;
  means.reserve(fields.fields.size());
  for (const auto & field : fields.fields)
  {
    means.push_back(MeanDisplacementMagnitude(field, region));
  }
  return means;
}

itk::Point<double, 2> GridCentre(const itk::ImageBase<2> * grid)
{
  const auto region = grid->GetLargestPossibleRegion();
  itk::ContinuousIndex<double, 2> centre;
  for (unsigned int d = 0; d < 2; ++d)
  {
    centre[d] = static_cast<double>(region.GetIndex(d)) + 0.5 * static_cast<double>(region.GetSize(d) - 1);
  }
  itk::Point<double, 2> point;
  grid->TransformContinuousIndexToPhysicalPoint(centre, point);
  return point;
}

namespace
{

/** The error for a point outside an image's grid. */
std::invalid_argument PointOutside(const itk::Point<double, 2> & point)
{
  std::ostringstream message;
  message << "the point (" << point[0] << ", " << point[1] << ") mm lies outside the image";
  return std::invalid_argument(message.str());
}

/** ||u(p)|| at a physical point (linear interpolation); throws std::invalid_argument outside the field's grid. */
double PointDisplacement(const DisplacementFieldType * field, const itk::Point<double, 2> & point)
{
  auto interpolator = itk::VectorLinearInterpolateImageFunction<DisplacementFieldType, double>::New();
  interpolator->SetInputImage(field);
  if (!interpolator->IsInsideBuffer(point))
  {
    throw PointOutside(point);
  }
  return interpolator->Evaluate(point).GetNorm();
}

} // namespace

std::vector<double> PointDisplacementCurve(const DisplacementFieldSequence & fields, const itk::Point<double, 2> & point)
{
  std::vector<double> curve;
  curve.reserve(fields.fields.size());
  for (const auto & field : fields.fields)
  {
    curve.push_back(PointDisplacement(field, point));
  }
  return curve;
}

double MeanOverFrames(const std::vector<double> & perFrame, std::size_t referenceFrame)
{
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < perFrame.size(); ++i)
  {
    if (i != referenceFrame)
    {
      sum += perFrame[i];
      ++count;
    }
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

namespace
{

/** Reports the overall progress of CompensateRespiratoryMotion: the frames' registrations and residual
 *  registrations share its first part, the analysis takes the rest. */
class CompensationProgressReport
{
public:
  CompensationProgressReport(const CompensationProgressCallback & callback, std::size_t frames, bool residual)
    : m_Callback(callback)
    , m_Frames(frames)
    , m_Steps(frames * (residual ? 2 : 1))
  {}

  /** One more frame finished `stage` (Registration or Residual); `stage` with no frame done when `done` is 0. */
  void Frames(CompensationProgress::Stage stage, std::size_t done)
  {
    m_StepsDone += done > 0 ? 1 : 0;
    Report(stage, done, m_Frames, FrameShare * static_cast<double>(m_StepsDone) / static_cast<double>(m_Steps));
  }
  void Analysis(bool finished) const
  {
    Report(CompensationProgress::Stage::Analysis, finished ? 1 : 0, 1, finished ? 1.0 : FrameShare);
  }

private:
  static constexpr double FrameShare = 0.96;

  void Report(CompensationProgress::Stage stage, std::size_t done, std::size_t total, double fraction) const
  {
    if (m_Callback)
    {
      CompensationProgress progress;
      progress.stage = stage;
      progress.framesDone = done;
      progress.framesTotal = total;
      progress.fraction = std::clamp(fraction, 0.0, 1.0);
      m_Callback(progress);
    }
  }

  const CompensationProgressCallback & m_Callback;
  std::size_t m_Frames;
  std::size_t m_Steps;
  std::size_t m_StepsDone = 0;
};

/** Frames per second of the analysis: the parameters' if set, else the time stamps'. */
double AnalysisFrameRate(const FrameSource & source, const CompensationParameters & parameters)
{
  return parameters.frameRate > 0.0 ? parameters.frameRate : FrameRate(source.Timestamps());
}

} // namespace

void CheckPointInside(const ImageType * image, const itk::Point<double, 2> & point)
{
  auto interpolator = itk::LinearInterpolateImageFunction<ImageType, double>::New();
  interpolator->SetInputImage(image);
  if (!interpolator->IsInsideBuffer(point))
  {
    throw PointOutside(point);
  }
}

void CheckCompensationInput(const FrameSource & source, const CompensationParameters & parameters)
{
  const std::size_t n = source.NumberOfFrames();
  CheckReferenceFrame(n, parameters.referenceFrame);
  if (n < 2)
  {
    throw std::invalid_argument("motion compensation needs a sequence of at least 2 frames (this one has 1)");
  }
  if (source.Timestamps().size() != n)
  {
    throw std::invalid_argument("the sequence needs one time stamp per frame");
  }
  const double frameRate = AnalysisFrameRate(source, parameters);
  if (!(frameRate > 0.0) || !std::isfinite(frameRate))
  {
    throw std::invalid_argument("the frame rate must be positive (check the time stamps or give a frame rate)");
  }
  if (parameters.trackPoint)
  {
    CheckPointInside(source.Frame(parameters.referenceFrame), *parameters.trackPoint);
  }
}

namespace
{

/** The measures of a checked input with their frame rate, time stamps and tracked point set, and their per-frame
 *  vectors sized. */
CompensationMeasures InitialMeasures(const FrameSource & source, const CompensationParameters & parameters)
{
  CheckCompensationInput(source, parameters);
  const std::size_t n = source.NumberOfFrames();
  CompensationMeasures measures;
  measures.timestamps = source.Timestamps();
  measures.frameRate = AnalysisFrameRate(source, parameters);
  measures.trackPoint =
    parameters.trackPoint ? *parameters.trackPoint : GridCentre(source.Frame(parameters.referenceFrame));
  measures.meanDisplacementBefore.assign(n, 0.0);
  measures.trackedBefore.assign(n, 0.0);
  if (parameters.computeResidual)
  {
    measures.meanDisplacementAfter.assign(n, 0.0);
    measures.trackedAfter.assign(n, 0.0);
  }
  if (parameters.computeConfidence)
  {
    measures.meanConfidence.assign(n, 1.0);
  }
  return measures;
}

/** A frame's results: its field's, its compensation's and its residual's measures, and what the sink receives. */
struct FrameWork
{
  CompensatedFrame frame;
  double meanBefore = 0.0;
  double trackedBefore = 0.0;
  double meanAfter = 0.0;
  double trackedAfter = 0.0;
  double meanConfidence = 1.0;
};

/** Warps frame `index` with its field, and measures it, its confidence and its residual as asked. */
FrameWork CompensateFrame(std::size_t index, const ImageType * reference, const ImageType * original,
                          DisplacementFieldType::Pointer field, RegistrationMethod & method,
                          const CompensationParameters & parameters, const ConfidenceEstimator & confidence,
                          const itk::Point<double, 2> & trackPoint)
{
  FrameWork work;
  CompensatedFrame & frame = work.frame;
  frame.index = index;
  frame.original = original;
  frame.field = field;
  frame.compensated = WarpFrame(original, field, 1);
  work.meanBefore = MeanDisplacementMagnitude(field, parameters.region);
  work.trackedBefore = PointDisplacement(field, trackPoint);
  const bool isReference = index == parameters.referenceFrame;
  if (parameters.computeConfidence)
  {
    if (isReference)
    {
      frame.confidence = ImageType::New();
      frame.confidence->CopyInformation(reference);
      frame.confidence->SetRegions(reference->GetLargestPossibleRegion());
      frame.confidence->Allocate();
      frame.confidence->FillBuffer(1.0f);
    }
    else
    {
      frame.confidence = RegistrationConfidence(method, reference, original, field, confidence);
    }
    work.meanConfidence = MeanValue(frame.confidence, parameters.region);
  }
  if (parameters.computeResidual)
  {
    // The residual is small and not smooth in time: every frame starts from zero.
    frame.residualField =
      isReference ? ZeroField(reference) : method.Register(reference, frame.compensated, nullptr);
    work.meanAfter = MeanDisplacementMagnitude(frame.residualField, parameters.region);
    work.trackedAfter = PointDisplacement(frame.residualField, trackPoint);
  }
  return work;
}

/** What the frames leave behind: their measures, the analysis's running sums and the report's frame. */
class CompensationGatherer
{
public:
  CompensationGatherer(const FrameSource & source, const CompensationParameters & parameters,
                       CompensationMeasures & measures, const ImageType * reference)
    : m_Parameters(parameters)
    , m_Measures(measures)
    , m_Reference(reference)
    , m_Signal(reference, source.NumberOfFrames(), parameters.signalMethod, parameters.region)
  {
    if (parameters.computeFrequencyMap)
    {
      // An explicit frame rate overrides the time stamps: the samples are uniform.
      m_Map.emplace(reference, source.NumberOfFrames(),
                    parameters.frameRate > 0.0 ? std::vector<double>() : source.Timestamps(), measures.frameRate,
                    parameters.spectrum);
    }
  }

  void Add(const FrameWork & work)
  {
    const std::size_t i = work.frame.index;
    m_Measures.meanDisplacementBefore[i] = work.meanBefore;
    m_Measures.trackedBefore[i] = work.trackedBefore;
    if (m_Parameters.computeResidual)
    {
      m_Measures.meanDisplacementAfter[i] = work.meanAfter;
      m_Measures.trackedAfter[i] = work.trackedAfter;
    }
    if (m_Parameters.computeConfidence)
    {
      m_Measures.meanConfidence[i] = work.meanConfidence;
    }
    m_Signal.Add(i, work.frame.field);
    if (m_Map)
    {
      m_Map->Add(i, work.frame.field);
    }
    // The report's frame: the largest mean displacement, the first such frame on a tie.
    LargestMotionFrame & largest = m_Measures.largestMotion;
    const bool better = !largest.original || work.meanBefore > m_LargestMotion ||
                        (work.meanBefore == m_LargestMotion && i < largest.index);
    if (i != m_Parameters.referenceFrame && better)
    {
      m_LargestMotion = work.meanBefore;
      largest.index = i;
      largest.reference = m_Reference;
      largest.original = work.frame.original;
      largest.compensated = work.frame.compensated.GetPointer();
      largest.confidence = work.frame.confidence.GetPointer();
    }
  }

  /** The respiratory signal of the fields, its spectrum and rate, the per-pixel dominant frequency and the motion
   *  reduction. */
  void Analyse(const std::vector<double> & timestamps)
  {
    CompensationMeasures & m = m_Measures;
    const std::size_t ref = m_Parameters.referenceFrame;
    m.reduction.before = MeanOverFrames(m.meanDisplacementBefore, ref);
    if (m_Parameters.computeResidual)
    {
      m.reduction.after = MeanOverFrames(m.meanDisplacementAfter, ref);
      m.reduction.reductionPercent =
        m.reduction.before > 0.0 ? 100.0 * (1.0 - m.reduction.after / m.reduction.before) : 0.0;
    }
    m.respiratorySignal = m_Signal.Signal();
    std::vector<double> uniform = m.respiratorySignal;
    if (m_Parameters.frameRate <= 0.0 && NeedsUniformResampling(timestamps, m.frameRate))
    {
      uniform = ResampleUniformly(timestamps, m.respiratorySignal, m.frameRate);
    }
    m.spectrum = ComputeSpectrum(uniform, m.frameRate, m_Parameters.spectrum);
    m.respirationRate = m.spectrum.Rate();
    m.dominantFrequency = m.spectrum.peakFound ? m.spectrum.peakFrequency : 0.0;
    if (m_Map)
    {
      m.dominantFrequencyMap = m_Map->Map();
    }
  }

private:
  const CompensationParameters & m_Parameters;
  CompensationMeasures & m_Measures;
  ImageType::ConstPointer m_Reference;
  RespiratorySignalAccumulator m_Signal;
  std::optional<FrequencyMapAccumulator> m_Map;
  double m_LargestMotion = 0.0;
};

} // namespace

CompensationMeasures CompensateRespiratoryMotion(const FrameSource & source, const CompensationParameters & parameters,
                                                 const CompensatedFrameSink & sink,
                                                 const CompensationProgressCallback & callback)
{
  CompensationMeasures measures = InitialMeasures(source, parameters);
  const ImageType::ConstPointer reference = source.Frame(parameters.referenceFrame);

  // Load: one method (one network) for the registration and the residual registration.
  const auto method = CreateRegistrationMethod(parameters.method, parameters.registration);
  const ConfidenceEstimator confidence =
    parameters.computeConfidence ? ConfidenceEstimator::Learned(parameters.confidenceModel) : ConfidenceEstimator();
  CompensationGatherer gatherer(source, parameters, measures, reference);
  CompensationProgressReport progress(callback, source.NumberOfFrames() - 1, parameters.computeResidual);
  progress.Frames(CompensationProgress::Stage::Registration, 0);

  std::mutex lock;
  auto finish = [&](const FrameWork & work) {
    gatherer.Add(work);
    if (sink)
    {
      sink(work.frame);
    }
  };
  {
    const std::lock_guard<std::mutex> guard(lock);
    finish(CompensateFrame(parameters.referenceFrame, reference, reference, ZeroField(reference), *method, parameters,
                           confidence, measures.trackPoint));
  }
  std::size_t registered = 0;
  RegisterInRuns(source, *method, parameters,
                 [&](std::size_t index, const ImageType * frame, const DisplacementFieldType::Pointer & field,
                     RegistrationMethod & runMethod) {
                   const FrameWork work =
                     CompensateFrame(index, reference, frame, field, runMethod, parameters, confidence, measures.trackPoint);
                   const std::lock_guard<std::mutex> guard(lock);
                   finish(work);
                   ++registered;
                   progress.Frames(CompensationProgress::Stage::Registration, registered);
                   if (parameters.computeResidual)
                   {
                     progress.Frames(CompensationProgress::Stage::Residual, registered);
                   }
                 });

  progress.Analysis(false);
  gatherer.Analyse(source.Timestamps());
  progress.Analysis(true);
  return measures;
}

CompensationResult CompensateRespiratoryMotion(const ImageSequence & sequence, const CompensationParameters & parameters,
                                               const CompensationProgressCallback & callback)
{
  CheckSequence(sequence, parameters.referenceFrame);
  const std::size_t n = sequence.frames.size();
  CompensationResult result;
  result.fields.fields.resize(n);
  result.fields.timestamps = sequence.timestamps;
  result.compensated.frames.resize(n);
  result.compensated.timestamps = sequence.timestamps;
  result.compensated.fromUInt8 = sequence.fromUInt8;
  if (parameters.computeResidual)
  {
    result.residualFields.fields.resize(n);
    result.residualFields.timestamps = sequence.timestamps;
  }
  if (parameters.computeConfidence)
  {
    result.confidence.frames.resize(n);
    result.confidence.timestamps = sequence.timestamps;
  }
  auto keep = [&](const CompensatedFrame & frame) {
    const std::size_t i = frame.index;
    result.fields.fields[i] = frame.field;
    result.compensated.frames[i] = frame.compensated;
    if (frame.residualField)
    {
      result.residualFields.fields[i] = frame.residualField;
    }
    if (frame.confidence)
    {
      result.confidence.frames[i] = frame.confidence;
    }
  };
  static_cast<CompensationMeasures &>(result) =
    CompensateRespiratoryMotion(InMemoryFrameSource(sequence), parameters, keep, callback);
  return result;
}

} // namespace uraft

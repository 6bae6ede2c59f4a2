#include "uraftMotionCompensation.h"

#include "uraftFlowEstimator.h"
#include "uraftForwardBackwardConfidence.h"
#include "uraftImageIO.h"
#include "uraftRegistrationMetrics.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkVectorLinearInterpolateImageFunction.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <mutex>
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

void CheckSequence(const ImageSequence & sequence, std::size_t referenceFrame)
{
  if (sequence.frames.empty())
  {
    throw std::invalid_argument("the sequence has no frame");
  }
  for (const auto & frame : sequence.frames)
  {
    if (!frame)
    {
      throw std::invalid_argument("the sequence holds an empty frame");
    }
  }
  if (referenceFrame >= sequence.frames.size())
  {
    throw std::invalid_argument("reference frame " + std::to_string(referenceFrame) + " is out of range (the sequence has " +
                                std::to_string(sequence.frames.size()) + " frames, 0 to " +
                                std::to_string(sequence.frames.size() - 1) + ")");
  }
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
  const std::size_t n = sequence.frames.size();
  const std::size_t ref = parameters.referenceFrame;
  const ImageType * reference = sequence.frames[ref];

  DisplacementFieldSequence result;
  result.fields.resize(n);
  result.timestamps = sequence.timestamps;
  result.fields[ref] = ZeroField(reference);

  // Outward from the reference, so that each frame's neighbour towards the reference is already registered.
  std::vector<std::size_t> order;
  for (std::size_t i = ref + 1; i < n; ++i)
  {
    order.push_back(i);
  }
  for (std::size_t i = ref; i-- > 0;)
  {
    order.push_back(i);
  }

  // Run r registers order[r * size / runs, (r + 1) * size / runs) in order, each frame from its predecessor's field.
  const std::size_t runs = std::max<std::size_t>(1, std::min(order.size(), ParallelFrames(parameters, method)));
  std::mutex progressLock;
  std::size_t done = 0;
  std::atomic<bool> failed{ false };
  auto registerRun = [&](RegistrationMethod & runMethod, std::size_t run) {
    const std::size_t begin = run * order.size() / runs;
    const std::size_t end = (run + 1) * order.size() / runs;
    for (std::size_t k = begin; k < end && !failed; ++k)
    {
      const std::size_t i = order[k];
      const std::size_t neighbour = i > ref ? i - 1 : i + 1;
      const bool warm = parameters.warmStart && k > begin && order[k - 1] == neighbour;
      result.fields[i] =
        runMethod.Register(reference, sequence.frames[i], warm ? result.fields[neighbour].GetPointer() : nullptr);
      if (callback)
      {
        const std::lock_guard<std::mutex> lock(progressLock);
        callback(++done, order.size());
      }
    }
  };
  if (runs <= 1)
  {
    registerRun(method, 0);
    return result;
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

std::vector<double> PointDisplacementCurve(const DisplacementFieldSequence & fields, const itk::Point<double, 2> & point)
{
  std::vector<double> curve;
  curve.reserve(fields.fields.size());
  for (const auto & field : fields.fields)
  {
    auto interpolator = itk::VectorLinearInterpolateImageFunction<DisplacementFieldType, double>::New();
    interpolator->SetInputImage(field);
    if (!interpolator->IsInsideBuffer(point))
    {
      std::ostringstream message;
      message << "the point (" << point[0] << ", " << point[1] << ") mm lies outside the image";
      throw std::invalid_argument(message.str());
    }
    curve.push_back(interpolator->Evaluate(point).GetNorm());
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

/** Reports the overall progress of CompensateRespiratoryMotion: registration and residual registration share its
 *  first part equally, the analysis takes the rest. */
class CompensationProgressReport
{
public:
  CompensationProgressReport(const CompensationProgressCallback & callback, bool residual)
    : m_Callback(callback)
    , m_RegistrationShare(residual ? 0.48 : 0.9)
  {}

  /** Progress of a registering stage (Registration or Residual), `done` of `total` frames. */
  void Frames(CompensationProgress::Stage stage, std::size_t done, std::size_t total) const
  {
    const double start = stage == CompensationProgress::Stage::Residual ? m_RegistrationShare : 0.0;
    Report(stage, done, total, start + m_RegistrationShare * static_cast<double>(done) / static_cast<double>(total));
  }
  void Analysis(bool finished) const
  {
    Report(CompensationProgress::Stage::Analysis, finished ? 1 : 0, 1, finished ? 1.0 : 2.0 * m_RegistrationShare);
  }

private:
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
  double m_RegistrationShare;
};

/** Refuses a sequence, frame rate or tracked point the compensation cannot use, before any registration; sets the
 *  result's frame rate and tracked point. */
void CheckCompensationInput(const ImageSequence & sequence, const CompensationParameters & parameters,
                            CompensationResult & result)
{
  CheckSequence(sequence, parameters.referenceFrame);
  const std::size_t n = sequence.frames.size();
  if (n < 2)
  {
    throw std::invalid_argument("motion compensation needs a sequence of at least 2 frames (this one has 1)");
  }
  if (sequence.timestamps.size() != n)
  {
    throw std::invalid_argument("the sequence needs one time stamp per frame");
  }
  result.frameRate = parameters.frameRate > 0.0 ? parameters.frameRate : sequence.FrameRate();
  if (!(result.frameRate > 0.0) || !std::isfinite(result.frameRate))
  {
    throw std::invalid_argument("the frame rate must be positive (check the time stamps or give a frame rate)");
  }
  const ImageType * reference = sequence.frames[parameters.referenceFrame];
  result.trackPoint = parameters.trackPoint ? *parameters.trackPoint : GridCentre(reference);
  DisplacementFieldSequence probe;
  probe.fields.push_back(ZeroField(reference));
  PointDisplacementCurve(probe, result.trackPoint); // throws for a point outside the image
}

/** The compensated frames registered to the reference again: the motion compensation left. */
void MeasureResidual(RegistrationMethod & method, const CompensationParameters & parameters,
                     const CompensationProgressReport & progress, CompensationResult & result)
{
  CompensationParameters residual = parameters;
  residual.warmStart = false; // the residual is small and not smooth in time: every frame starts from zero
  const std::size_t n = result.compensated.frames.size();
  progress.Frames(CompensationProgress::Stage::Residual, 0, n - 1);
  result.residualFields = RegisterSequence(result.compensated, method, residual, [&](std::size_t done, std::size_t total) {
    progress.Frames(CompensationProgress::Stage::Residual, done, total);
  });
  result.meanDisplacementAfter = MeanDisplacementPerFrame(result.residualFields, parameters.region);
  result.reduction.after = MeanOverFrames(result.meanDisplacementAfter, parameters.referenceFrame);
  result.reduction.reductionPercent =
    result.reduction.before > 0.0 ? 100.0 * (1.0 - result.reduction.after / result.reduction.before) : 0.0;
  result.trackedAfter = PointDisplacementCurve(result.residualFields, result.trackPoint);
}

/** Every field's confidence (RegistrationConfidence) and its mean over the region; the reference's is 1. */
void MeasureConfidence(const ImageSequence & sequence, RegistrationMethod & method,
                       const CompensationParameters & parameters, CompensationResult & result)
{
  const ImageType * reference = sequence.frames[parameters.referenceFrame];
  result.confidence.timestamps = sequence.timestamps;
  for (std::size_t i = 0; i < sequence.frames.size(); ++i)
  {
    ImageType::Pointer confidence;
    if (i == parameters.referenceFrame)
    {
      confidence = ImageType::New();
      confidence->CopyInformation(reference);
      confidence->SetRegions(reference->GetLargestPossibleRegion());
      confidence->Allocate();
      confidence->FillBuffer(1.0f);
    }
    else
    {
      confidence = RegistrationConfidence(method, reference, sequence.frames[i], result.fields.fields[i]);
    }
    result.meanConfidence.push_back(MeanValue(confidence, parameters.region));
    result.confidence.frames.push_back(confidence);
  }
}

/** The respiratory signal of the fields, its spectrum and rate, and the per-pixel dominant frequency. */
void AnalyseRespiration(const ImageSequence & sequence, const CompensationParameters & parameters,
                        CompensationResult & result)
{
  result.respiratorySignal = RespiratorySignal(result.fields, parameters.signalMethod, parameters.region);
  std::vector<double> uniform = result.respiratorySignal;
  if (parameters.frameRate <= 0.0 && NeedsUniformResampling(sequence.timestamps, result.frameRate))
  {
    uniform = ResampleUniformly(sequence.timestamps, result.respiratorySignal, result.frameRate);
  }
  result.spectrum = ComputeSpectrum(uniform, result.frameRate, parameters.spectrum);
  result.respirationRate = result.spectrum.Rate();
  result.dominantFrequency = result.spectrum.peakFound ? result.spectrum.peakFrequency : 0.0;
  if (parameters.computeFrequencyMap)
  {
    DisplacementFieldSequence analysed = result.fields;
    if (parameters.frameRate > 0.0)
    {
      analysed.timestamps.clear(); // an explicit frame rate overrides the time stamps: samples are uniform
    }
    result.dominantFrequencyMap = DominantFrequencyMap(analysed, result.frameRate, parameters.spectrum);
  }
}

} // namespace

CompensationResult CompensateRespiratoryMotion(const ImageSequence & sequence, const CompensationParameters & parameters,
                                               const CompensationProgressCallback & callback)
{
  CompensationResult result;
  CheckCompensationInput(sequence, parameters, result);

  // Load: one method (one network) for the registration and the residual registration.
  const auto method = CreateRegistrationMethod(parameters.method, parameters.registration);
  const CompensationProgressReport progress(callback, parameters.computeResidual);

  // Register every frame to the reference.
  progress.Frames(CompensationProgress::Stage::Registration, 0, sequence.frames.size() - 1);
  result.fields = RegisterSequence(sequence, *method, parameters, [&](std::size_t done, std::size_t total) {
    progress.Frames(CompensationProgress::Stage::Registration, done, total);
  });

  // Warp, and measure the motion the fields found, and how far each field can be trusted.
  result.compensated = WarpSequence(sequence, result.fields);
  if (parameters.computeConfidence)
  {
    MeasureConfidence(sequence, *method, parameters, result);
  }
  result.meanDisplacementBefore = MeanDisplacementPerFrame(result.fields, parameters.region);
  result.reduction.before = MeanOverFrames(result.meanDisplacementBefore, parameters.referenceFrame);
  result.trackedBefore = PointDisplacementCurve(result.fields, result.trackPoint);

  if (parameters.computeResidual)
  {
    MeasureResidual(*method, parameters, progress, result);
  }

  progress.Analysis(false);
  AnalyseRespiration(sequence, parameters, result);
  progress.Analysis(true);
  return result;
}

} // namespace uraft

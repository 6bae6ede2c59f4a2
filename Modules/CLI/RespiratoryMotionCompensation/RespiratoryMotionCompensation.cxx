// Respiratory motion compensation of a 2D+t ultrasound sequence: registers every frame to a reference, writes the
// compensated sequence, the fields, per-frame and spectrum tables and a report, and prints the table and the rate.

#include "RespiratoryMotionCompensationReport.h"
#include "RespiratoryMotionCompensationXMLDescription.h"

#include "uraftAtomicOutput.h"
#include "uraftCommandLine.h"
#include "uraftConfidenceEstimator.h"
#include "uraftFlowEstimator.h"
#include "uraftImageIO.h"
#include "uraftMotionCompensation.h"
#include "uraftProgressReporter.h"
#include "uraftSequenceFrameWriter.h"
#include "uraftRegistrationMethodArguments.h"
#include "uraftSequenceAdaptation.h"

#include "itkMultiThreaderBase.h"

#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

namespace
{

using namespace uraft;

void WriteText(const std::string & text, const std::filesystem::path & path)
{
  AtomicOutput output(path);
  std::ofstream stream(output.TemporaryPath());
  stream << text;
  stream.close();
  if (!stream)
  {
    throw std::runtime_error("cannot write " + path.string());
  }
  output.Commit();
}

std::string FrameTable(const CompensationMeasures & r)
{
  std::ostringstream csv;
  csv << std::setprecision(8)
      << "index,time_s,mean_displacement_before_mm,residual_after_mm,tracked_before_mm,tracked_after_mm,"
         "mean_confidence\n";
  auto optional = [](const std::vector<double> & values, std::size_t i) {
    return values.empty() ? std::string() : std::to_string(values[i]);
  };
  for (std::size_t i = 0; i < r.timestamps.size(); ++i)
  {
    csv << i << ',' << r.timestamps[i] << ',' << r.meanDisplacementBefore[i] << ','
        << optional(r.meanDisplacementAfter, i) << ',' << r.trackedBefore[i] << ',' << optional(r.trackedAfter, i) << ','
        << optional(r.meanConfidence, i) << '\n';
  }
  return csv.str();
}

std::string SpectrumTable(const Spectrum & spectrum)
{
  std::ostringstream csv;
  csv << std::setprecision(10) << "frequency_hz,rate_breaths_per_min,amplitude_mm\n";
  for (std::size_t k = 0; k < spectrum.frequency.size(); ++k)
  {
    csv << spectrum.frequency[k] << ',' << 60.0 * spectrum.frequency[k] << ',' << spectrum.amplitude[k] << '\n';
  }
  return csv.str();
}

/** A value of the residual, or "-" where the residual was not measured. */
std::string Measured(const std::vector<double> & values, std::size_t i)
{
  std::ostringstream text;
  text << std::fixed << std::setprecision(3);
  if (values.empty())
  {
    text << '-';
  }
  else
  {
    text << values[i];
  }
  return text.str();
}

void PrintSummary(const CompensationMeasures & r)
{
  std::cout << std::fixed << std::setprecision(3) << "frame  time(s)  before(mm)  after(mm)  point before  point after\n";
  for (std::size_t i = 0; i < r.timestamps.size(); ++i)
  {
    std::cout << std::setw(5) << i << std::setw(9) << r.timestamps[i] << std::setw(12)
              << r.meanDisplacementBefore[i] << std::setw(11) << Measured(r.meanDisplacementAfter, i) << std::setw(14)
              << r.trackedBefore[i] << std::setw(13) << Measured(r.trackedAfter, i) << '\n';
  }
  if (r.meanDisplacementAfter.empty())
  {
    std::cout << "mean displacement before: " << r.reduction.before
              << " mm, after: not measured (--skipResidual), reduction: not measured\n";
  }
  else
  {
    std::cout << "mean displacement before: " << r.reduction.before << " mm, after: " << r.reduction.after
              << " mm, reduction: " << std::setprecision(1) << r.reduction.reductionPercent << " %\n";
  }
  if (r.spectrum.peakFound)
  {
    std::cout << std::setprecision(2) << "respiration rate: " << r.respirationRate << " breaths/min ("
              << std::setprecision(4) << r.dominantFrequency << " Hz)\n";
  }
  else
  {
    std::cout << "respiration rate: not measurable (sequence too short or frame rate too low for the band)\n";
  }
  std::cout.unsetf(std::ios::floatfield);
  std::cout << std::flush;
}

/** --adaptationSteps (the network's steps) and --fineUpdateAdaptationSteps (its fine update's, by
 *  default as many), and --seed. */
AdaptationOptions Adaptation(const cli::Arguments & a)
{
  AdaptationOptions options;
  options.steps = a.GetInt("adaptationSteps");
  const int fineUpdateSteps = a.GetInt("fineUpdateAdaptationSteps");
  options.fineUpdateSteps = fineUpdateSteps < 0 ? options.steps : fineUpdateSteps;
  options.seed = static_cast<std::uint64_t>(a.GetInt("seed"));
  return options;
}

CompensationParameters Parameters(const cli::Arguments & a)
{
  CompensationParameters p;
  p.method = a.GetString("registrationMethod");
  p.registration = cli::ReadRegistrationMethodSettings(a);
  p.parallelFrames = static_cast<unsigned int>(a.GetInt("parallelFrames"));
  p.region.borderMargin = static_cast<unsigned int>(a.GetInt("borderMargin"));
  p.spectrum.minimumRate = a.GetDouble("minimumRate");
  p.spectrum.maximumRate = a.GetDouble("maximumRate");
  p.signalMethod = a.GetString("signalMethod") == "meanAxial" ? RespiratorySignalMethod::MeanAxial
                                                               : RespiratorySignalMethod::PrincipalComponent;
  p.computeResidual = !a.GetBool("skipResidual");
  p.computeConfidence = a.HasValue("outputConfidenceSequence");
  if (a.HasValue("confidenceModel"))
  {
    if (!p.computeConfidence)
    {
      throw cli::UsageError("--confidenceModel needs --outputConfidenceSequence");
    }
    p.confidenceModel = a.GetString("confidenceModel");
  }
  if (p.computeConfidence)
  {
    ConfidenceEstimator::Learned(p.confidenceModel); // a bad file is refused before any registration
  }
  const AdaptationOptions adaptation = Adaptation(a);
  const bool adapts = adaptation.steps > 0 || adaptation.fineUpdateSteps > 0;
  if ((adapts || a.HasValue("outputModel")) && p.method != "uraft")
  {
    throw cli::UsageError("--adaptationSteps and --outputModel adapt the U-RAFT model: use --registrationMethod uraft");
  }
  if (a.HasValue("outputModel") && !adapts)
  {
    throw cli::UsageError("--outputModel needs --adaptationSteps or --fineUpdateAdaptationSteps");
  }
  p.computeFrequencyMap = a.HasValue("outputReport"); // only the report shows it
  p.warmStart = !a.GetBool("coldStart");
  if (a.HasValue("trackPoint"))
  {
    const std::vector<double> point = a.GetDoubleVector("trackPoint");
    if (point.size() != 2)
    {
      throw cli::UsageError("--trackPoint needs two values x,y in mm");
    }
    p.trackPoint = itk::Point<double, 2>();
    (*p.trackPoint)[0] = point[0];
    (*p.trackPoint)[1] = point[1];
  }
  if (a.WasGiven("frameRate"))
  {
    p.frameRate = a.GetDouble("frameRate");
    if (!(p.frameRate > 0.0))
    {
      throw cli::UsageError("--frameRate must be positive");
    }
  }
  if (a.GetInt("referenceFrame") < 0)
  {
    throw cli::UsageError("--referenceFrame must be 0 or more");
  }
  p.referenceFrame = static_cast<std::size_t>(a.GetInt("referenceFrame"));
  if (!(p.spectrum.maximumRate > p.spectrum.minimumRate))
  {
    throw cli::UsageError("--maximumRate must exceed --minimumRate");
  }
  return p;
}

/** The frames adaptation draws its pairs from: all of them up to 256, evenly spread ones beyond, so that the
 *  compensation's memory still does not grow with the sequence. */
ImageSequence AdaptationFrames(const FrameSource & source)
{
  constexpr std::size_t MaximumFrames = 256;
  const std::size_t n = source.NumberOfFrames();
  const std::size_t count = std::min(n, MaximumFrames);
  ImageSequence frames;
  for (std::size_t k = 0; k < count; ++k)
  {
    const std::size_t i = count > 1 ? k * (n - 1) / (count - 1) : 0;
    auto frame = ImageType::New();
    frame->Graft(source.Frame(i));
    frames.frames.push_back(frame);
    frames.timestamps.push_back(source.Timestamps()[i]);
  }
  return frames;
}

/** The adaptation: a copy of the model fine-tuned on the sequence's own frames (the network, then its fine update
 *  where it has one: AdaptToSequence, AdaptFineUpdateToSequence), which compensates it (and is written with
 *  --outputModel); the model file is only read. */
void AdaptModel(const cli::Arguments & a, const AdaptationOptions & options, const FrameSource & source,
                CompensationParameters & p)
{
  const ImageSequence sequence = AdaptationFrames(source);
  const URAFTSettings & uraft = p.registration.uraft;
  const Model model =
    LoadModel(uraft.modelFileName.empty() ? DefaultModelPath() : std::filesystem::path(uraft.modelFileName));
  if (!model.fineUpdate && a.GetInt("fineUpdateAdaptationSteps") > 0)
  {
    throw cli::UsageError("--fineUpdateAdaptationSteps: the model has no fine update");
  }
  SetNumberOfThreads(uraft.threads);
  Model adapted = model; // AdaptToSequence and AdaptFineUpdateToSequence each return a copy
  if (options.steps > 0)
  {
    cli::ProgressBar bar("Adapting the network", options.steps, std::cerr);
    adapted = AdaptToSequence(model, sequence, options, [&](const TrainingProgress & step) {
      std::ostringstream loss;
      loss << "loss " << std::fixed << std::setprecision(4) << step.loss;
      bar.Update(step.step, loss.str());
    });
    bar.Finish();
  }
  if (adapted.fineUpdate && options.fineUpdateSteps > 0)
  {
    cli::ProgressBar fineBar("Adapting the fine update", options.fineUpdateSteps, std::cerr);
    adapted = AdaptFineUpdateToSequence(adapted, sequence, options, [&](const FineUpdateTrainingProgress & step) {
      std::ostringstream loss;
      loss << "loss " << std::fixed << std::setprecision(3) << step.loss << " px";
      fineBar.Update(step.step, loss.str());
    });
    fineBar.Finish();
  }
  if (a.HasValue("outputModel"))
  {
    SaveModel(adapted, a.GetString("outputModel"));
  }
  p.registration.flowEstimator = std::make_shared<FlowEstimator>(adapted, ParseDevice(uraft.device));
}

/** The sequence outputs asked for, written frame by frame as the compensation hands them on, each complete before
 *  it is committed (RunModule then moves every output into place together). */
class SequenceOutputs
{
public:
  SequenceOutputs(const cli::Arguments & a, const FrameSource & source, const ImageType * grid)
  {
    using Pixel = SequenceFrameWriter::Pixel;
    const std::vector<double> & times = source.Timestamps();
    if (a.HasValue("outputSequence"))
    {
      m_Compensated.emplace(a.GetString("outputSequence"), grid, times, source.IsUInt8() ? Pixel::UInt8 : Pixel::Float);
    }
    if (a.HasValue("outputDisplacementFieldSequence"))
    {
      m_Fields.emplace(a.GetString("outputDisplacementFieldSequence"), grid, times, Pixel::Displacement);
    }
    if (a.HasValue("outputConfidenceSequence"))
    {
      m_Confidence.emplace(a.GetString("outputConfidenceSequence"), grid, times, Pixel::Float);
    }
  }

  void Write(const CompensatedFrame & frame)
  {
    if (m_Compensated)
    {
      m_Compensated->WriteFrame(frame.index, frame.compensated);
    }
    if (m_Fields)
    {
      m_Fields->WriteField(frame.index, frame.field);
    }
    if (m_Confidence)
    {
      m_Confidence->WriteFrame(frame.index, frame.confidence);
    }
  }

  void Commit()
  {
    for (auto * writer : { &m_Compensated, &m_Fields, &m_Confidence })
    {
      if (*writer)
      {
        (*writer)->Commit();
      }
    }
  }

private:
  std::optional<SequenceFrameWriter> m_Compensated;
  std::optional<SequenceFrameWriter> m_Fields;
  std::optional<SequenceFrameWriter> m_Confidence;
};

} // namespace

int main(int argc, char * argv[])
{
  return cli::RunModule(RespiratoryMotionCompensationXML, argc, argv, [](cli::Arguments & a) {
    CompensationParameters parameters = Parameters(a);
    if (parameters.registration.uraft.threads > 0)
    {
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(parameters.registration.uraft.threads);
    }
    cli::ProgressReporter progress("RespiratoryMotionCompensation", "Respiratory motion compensation");
    const FileFrameSource source(a.GetString("inputSequence"), parameters.frameRate);
    CheckCompensationInput(source, parameters); // before an adaptation of minutes
    if (const AdaptationOptions adaptation = Adaptation(a); adaptation.steps > 0 || adaptation.fineUpdateSteps > 0)
    {
      AdaptModel(a, adaptation, source, parameters);
    }
    progress.Progress(0.02);

    // A terminal progress bar with an estimated time of arrival for long sequences.
    std::unique_ptr<cli::ProgressBar> bar;
    if (const std::size_t frames = source.NumberOfFrames(); frames >= 30)
    {
      bar = std::make_unique<cli::ProgressBar>("Registering frames", static_cast<long long>(frames - 1), std::cerr);
    }
    SequenceOutputs outputs(a, source, source.Frame(parameters.referenceFrame));
    const CompensationMeasures result = CompensateRespiratoryMotion(
      source, parameters, [&](const CompensatedFrame & frame) { outputs.Write(frame); },
      [&](const CompensationProgress & p) {
        progress.Progress(0.02 + 0.9 * p.fraction);
        if (p.framesTotal > 0)
        {
          progress.StageProgress(static_cast<double>(p.framesDone) / static_cast<double>(p.framesTotal));
        }
        if (bar && p.stage == CompensationProgress::Stage::Registration && p.framesDone > 0)
        {
          bar->Update(static_cast<long long>(p.framesDone), "frames");
        }
      });
    if (bar)
    {
      bar->Finish();
    }
    outputs.Commit();
    if (a.HasValue("outputTable"))
    {
      WriteText(FrameTable(result), a.GetString("outputTable"));
    }
    if (a.HasValue("outputSpectrum"))
    {
      WriteText(SpectrumTable(result.spectrum), a.GetString("outputSpectrum"));
    }
    if (a.HasValue("outputReport"))
    {
      report::WriteReport(result, parameters, a.GetString("outputReport"));
    }
    PrintSummary(result);

    a.SetReturnValue("meanDisplacementBefore", result.reduction.before);
    if (parameters.computeResidual)
    {
      a.SetReturnValue("meanDisplacementAfter", result.reduction.after);
      a.SetReturnValue("reductionPercent", result.reduction.reductionPercent);
    }
    else
    {
      a.SetReturnValue("meanDisplacementAfter", "not measured");
      a.SetReturnValue("reductionPercent", "not measured");
    }
    if (parameters.computeConfidence)
    {
      a.SetReturnValue("meanConfidence", MeanOverFrames(result.meanConfidence, parameters.referenceFrame));
    }
    else
    {
      a.SetReturnValue("meanConfidence", "not measured");
    }
    a.SetReturnValue("respirationRate", result.respirationRate);
    a.SetReturnValue("dominantFrequency", result.dominantFrequency);
    progress.Progress(1.0);
    return 0;
  });
}

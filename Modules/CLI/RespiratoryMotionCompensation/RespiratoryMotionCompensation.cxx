// Respiratory motion compensation of a 2D+t ultrasound sequence: registers every frame to a reference, writes the
// compensated sequence, the fields, per-frame and spectrum tables and a report, and prints the table and the rate.

#include "RespiratoryMotionCompensationReport.h"
#include "RespiratoryMotionCompensationXMLDescription.h"

#include "uraftAtomicOutput.h"
#include "uraftCommandLine.h"
#include "uraftFlowEstimator.h"
#include "uraftImageIO.h"
#include "uraftMotionCompensation.h"
#include "uraftProgressReporter.h"
#include "uraftSequenceIO.h"
#include "uraftRegistrationMethodArguments.h"
#include "uraftSequenceAdaptation.h"

#include "itkMultiThreaderBase.h"

#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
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

std::string FrameTable(const ImageSequence & sequence, const CompensationResult & r)
{
  std::ostringstream csv;
  csv << std::setprecision(8)
      << "index,time_s,mean_displacement_before_mm,residual_after_mm,tracked_before_mm,tracked_after_mm,"
         "mean_confidence\n";
  auto optional = [](const std::vector<double> & values, std::size_t i) {
    return values.empty() ? std::string() : std::to_string(values[i]);
  };
  for (std::size_t i = 0; i < sequence.frames.size(); ++i)
  {
    csv << i << ',' << sequence.timestamps[i] << ',' << r.meanDisplacementBefore[i] << ','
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

void PrintSummary(const ImageSequence & sequence, const CompensationResult & r)
{
  std::cout << std::fixed << std::setprecision(3) << "frame  time(s)  before(mm)  after(mm)  point before  point after\n";
  for (std::size_t i = 0; i < sequence.frames.size(); ++i)
  {
    std::cout << std::setw(5) << i << std::setw(9) << sequence.timestamps[i] << std::setw(12)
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
  if ((a.GetInt("adaptationSteps") > 0 || a.HasValue("outputModel")) && p.method != "uraft")
  {
    throw cli::UsageError("--adaptationSteps and --outputModel adapt the U-RAFT network: use --registrationMethod uraft");
  }
  if (a.HasValue("outputModel") && a.GetInt("adaptationSteps") == 0)
  {
    throw cli::UsageError("--outputModel needs --adaptationSteps");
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

/** --adaptationSteps: a copy of the network fine-tuned on the sequence's own frames, which compensates it (and is
 *  written with --outputModel); the model file is only read. */
void AdaptNetwork(const cli::Arguments & a, const ImageSequence & sequence, CompensationParameters & p)
{
  const URAFTSettings & uraft = p.registration.uraft;
  const Model model =
    LoadModel(uraft.modelFileName.empty() ? DefaultModelPath() : std::filesystem::path(uraft.modelFileName));
  SetNumberOfThreads(uraft.threads);
  AdaptationOptions options;
  options.steps = a.GetInt("adaptationSteps");
  options.seed = static_cast<std::uint64_t>(a.GetInt("seed"));
  cli::ProgressBar bar("Adapting the network", options.steps, std::cerr);
  const Model adapted = AdaptToSequence(model, sequence, options, [&](const TrainingProgress & step) {
    std::ostringstream loss;
    loss << "loss " << std::fixed << std::setprecision(4) << step.loss;
    bar.Update(step.step, loss.str());
  });
  bar.Finish();
  if (a.HasValue("outputModel"))
  {
    SaveModel(adapted, a.GetString("outputModel"));
  }
  p.registration.flowEstimator = std::make_shared<FlowEstimator>(adapted, ParseDevice(uraft.device));
}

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
    ImageSequence sequence = ReadSequence(a.GetString("inputSequence"), parameters.frameRate, 2);
    for (auto & frame : sequence.frames)
    {
      frame = WithFinitePixels(frame);
    }
    if (parameters.referenceFrame >= sequence.frames.size())
    {
      throw std::runtime_error("--referenceFrame " + std::to_string(parameters.referenceFrame) +
                               " is out of range: the sequence has " + std::to_string(sequence.frames.size()) +
                               " frames (0 to " + std::to_string(sequence.frames.size() - 1) + ")");
    }
    if (!(parameters.frameRate > 0.0) && !(sequence.FrameRate() > 0.0))
    {
      throw std::runtime_error("the sequence's time stamps give no positive frame rate; give --frameRate");
    }
    if (a.GetInt("adaptationSteps") > 0)
    {
      AdaptNetwork(a, sequence, parameters);
    }
    progress.Progress(0.02);

    // A terminal progress bar with an estimated time of arrival for long sequences.
    const std::size_t steps = (sequence.frames.size() - 1) * (parameters.computeResidual ? 2 : 1);
    std::unique_ptr<cli::ProgressBar> bar;
    if (sequence.frames.size() >= 30)
    {
      bar = std::make_unique<cli::ProgressBar>("Registering frames", static_cast<long long>(steps), std::cerr);
    }
    std::size_t done = 0;
    const CompensationResult result =
      CompensateRespiratoryMotion(sequence, parameters, [&](const CompensationProgress & p) {
        progress.Progress(0.02 + 0.9 * p.fraction);
        if (p.framesTotal > 0)
        {
          progress.StageProgress(static_cast<double>(p.framesDone) / static_cast<double>(p.framesTotal));
        }
        if (bar && p.stage != CompensationProgress::Stage::Analysis && p.framesDone > 0)
        {
          bar->Update(static_cast<long long>(++done),
                      p.stage == CompensationProgress::Stage::Registration ? "registration" : "residual");
        }
      });
    if (bar)
    {
      bar->Finish();
    }

    if (a.HasValue("outputSequence"))
    {
      // Uncompressed: the speckle of a scanner's frames gains a fifth at twice the writing time.
      WriteSequence(result.compensated, a.GetString("outputSequence"), sequence.fromUInt8, /*compress=*/false);
    }
    if (a.HasValue("outputDisplacementFieldSequence"))
    {
      WriteDisplacementFieldSequence(result.fields, a.GetString("outputDisplacementFieldSequence"));
    }
    if (a.HasValue("outputConfidenceSequence"))
    {
      WriteSequence(result.confidence, a.GetString("outputConfidenceSequence"), false, /*compress=*/false);
    }
    if (a.HasValue("outputTable"))
    {
      WriteText(FrameTable(sequence, result), a.GetString("outputTable"));
    }
    if (a.HasValue("outputSpectrum"))
    {
      WriteText(SpectrumTable(result.spectrum), a.GetString("outputSpectrum"));
    }
    if (a.HasValue("outputReport"))
    {
      report::WriteReport(sequence, result, parameters, a.GetString("outputReport"));
    }
    PrintSummary(sequence, result);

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

// Deformable registration of two 2-D ultrasound frames: reads them, registers, writes the field and the
// warped image, and reports the field's statistics as return parameters.

#include "URAFTRegistrationXMLDescription.h"

#include "uraftCommandLine.h"
#include "uraftConfidenceEstimator.h"
#include "uraftFrameWarp.h"
#include "uraftImageIO.h"
#include "uraftImageSimilarity.h"
#include "uraftProgressReporter.h"
#include "uraftRegistrationMethodArguments.h"
#include "uraftRegistrationMetrics.h"

#include "itkMultiThreaderBase.h"

namespace
{

using namespace uraft;

/** Forwards an ITK filter's progress to the Slicer progress protocol. */
itk::CStyleCommand::Pointer ProgressCommand(cli::ProgressReporter & progress)
{
  auto command = itk::CStyleCommand::New();
  command->SetClientData(&progress);
  command->SetCallback([](itk::Object * caller, const itk::EventObject &, void * reporter) {
    const double fraction = static_cast<itk::ProcessObject *>(caller)->GetProgress();
    static_cast<cli::ProgressReporter *>(reporter)->StageProgress(fraction);
    static_cast<cli::ProgressReporter *>(reporter)->Progress(0.05 + 0.85 * fraction);
  });
  return command;
}

} // namespace

int main(int argc, char * argv[])
{
  return cli::RunModule(URAFTRegistrationXML, argc, argv, [](cli::Arguments & a) {
    if (!a.WasGiven("outputDisplacementFieldVolume") && !a.WasGiven("outputVolume") &&
        !a.WasGiven("outputConfidenceVolume"))
    {
      throw cli::UsageError("give --outputDisplacementFieldVolume, --outputVolume, --outputConfidenceVolume or more");
    }
    if (a.GetInt("threads") > 0)
    {
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(a.GetInt("threads"));
    }
    if (a.HasValue("confidenceModel") && !a.WasGiven("outputConfidenceVolume"))
    {
      throw cli::UsageError("--confidenceModel needs --outputConfidenceVolume");
    }
    // Loaded first, so that a bad file is refused before the registration.
    const ConfidenceEstimator confidenceEstimator = a.WasGiven("outputConfidenceVolume")
      ? ConfidenceEstimator::Learned(a.HasValue("confidenceModel") ? a.GetString("confidenceModel") : "")
      : ConfidenceEstimator();
    cli::ProgressReporter progress("URAFTRegistration", "Deformable registration of two 2-D frames");
    const ImageType::Pointer fixed = WithFinitePixels(ReadImage(a.GetString("fixedVolume")));
    const ImageType::Pointer moving = WithFinitePixels(ReadImage(a.GetString("movingVolume")));
    progress.Progress(0.05);

    const auto method = CreateRegistrationMethod(a.GetString("registrationMethod"), cli::ReadRegistrationMethodSettings(a));
    method->SetProgressObserver(ProgressCommand(progress));
    const DisplacementFieldType::Pointer field = method->Register(fixed, moving, nullptr);
    const ImageType::Pointer warped = WarpFrame(moving, field);
    progress.Progress(0.9);

    if (a.WasGiven("outputDisplacementFieldVolume"))
    {
      WriteDisplacementField(field, a.GetString("outputDisplacementFieldVolume"));
    }
    if (a.WasGiven("outputVolume"))
    {
      WriteImage(warped, a.GetString("outputVolume"));
    }
    if (a.WasGiven("outputConfidenceVolume"))
    {
      method->SetProgressObserver(nullptr); // the swapped pair's registration is not the module's progress
      const ImageType::Pointer confidence = RegistrationConfidence(*method, fixed, moving, field, confidenceEstimator);
      WriteImage(confidence, a.GetString("outputConfidenceVolume"));
      a.SetReturnValue("meanConfidence", MeanValue(confidence));
    }
    a.SetReturnValue("meanDisplacement", MeanDisplacementMagnitude(field));
    a.SetReturnValue("nccBefore", NormalizedCrossCorrelation(fixed, ResampleOntoGrid(moving, fixed)));
    a.SetReturnValue("ncc", NormalizedCrossCorrelation(fixed, warped));
    a.SetReturnValue("foldingPercentage", FoldingPercentage(field));
    progress.Progress(1.0);
    return 0;
  });
}

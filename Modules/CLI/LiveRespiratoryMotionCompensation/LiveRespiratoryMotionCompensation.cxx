// Live respiratory motion compensation: takes the frames an OpenIGTLink server streams, registers each to a
// reference, and serves the compensated frame, the field, a tracked point and the breathing to OpenIGTLink consumers.

#include "LiveRespiratoryMotionCompensationXMLDescription.h"

#include "uraftCommandLine.h"
#include "uraftFrameWarp.h"
#include "uraftIGTLFrameReceiver.h"
#include "uraftIGTLResultServer.h"
#include "uraftMotionCompensation.h"
#include "uraftRegistrationMethodArguments.h"
#include "uraftSequenceIO.h"
#include "uraftSlidingRespiration.h"

#include "itkMultiThreaderBase.h"
#include "itkVectorLinearInterpolateImageFunction.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

namespace
{

using namespace uraft;
using namespace std::chrono_literals;

std::atomic<bool> StopRequested{ false };

/** The module's settings, checked. */
struct LiveSettings
{
  live::FrameReceiver::Settings input;
  int outputPort = 18945;
  bool reconnect = false;
  std::size_t maximumFrames = 0;
  std::size_t referenceFrame = 0;
  std::optional<itk::Point<double, 2>> trackPoint;
  double windowSeconds = 20.0;
  std::string method;
  RegistrationMethodSettings registration;
};

LiveSettings ReadSettings(const cli::Arguments & a)
{
  LiveSettings settings;
  const std::string server = a.GetString("inputServer");
  const auto colon = server.rfind(':');
  try
  {
    if (colon == std::string::npos || colon == 0)
    {
      throw std::invalid_argument("no port");
    }
    settings.input.host = server.substr(0, colon);
    std::size_t end = 0;
    settings.input.port = std::stoi(server.substr(colon + 1), &end);
    if (end != server.size() - colon - 1 || settings.input.port < 1 || settings.input.port > 65535)
    {
      throw std::invalid_argument("bad port");
    }
  }
  catch (const std::exception &)
  {
    throw cli::UsageError("--inputServer must be host:port, not '" + server + "'");
  }
  settings.input.device = a.GetString("inputDevice");
  settings.input.maximumFramePixels = static_cast<std::size_t>(a.GetInt("maximumFramePixels"));
  settings.input.bufferedFrames = static_cast<std::size_t>(a.GetInt("bufferedFrames"));
  settings.outputPort = a.GetInt("outputPort");
  settings.reconnect = a.GetBool("reconnect");
  settings.maximumFrames = static_cast<std::size_t>(a.GetInt("maximumFrames"));
  settings.referenceFrame = static_cast<std::size_t>(a.GetInt("referenceFrame"));
  settings.windowSeconds = a.GetDouble("windowSeconds");
  if (a.HasValue("trackPoint"))
  {
    const std::vector<double> point = a.GetDoubleVector("trackPoint");
    if (point.size() != 2)
    {
      throw cli::UsageError("--trackPoint needs two values x,y in mm");
    }
    settings.trackPoint = itk::Point<double, 2>();
    (*settings.trackPoint)[0] = point[0];
    (*settings.trackPoint)[1] = point[1];
  }
  settings.method = a.GetString("registrationMethod");
  settings.registration = cli::ReadRegistrationMethodSettings(a);
  return settings;
}

/** The value below which `share` of the values lie (nearest rank); 0 for none. */
double Percentile(std::vector<double> values, double share)
{
  if (values.empty())
  {
    return 0.0;
  }
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(share * static_cast<double>(values.size())));
  return values[std::min(values.size() - 1, rank > 0 ? rank - 1 : 0)];
}

/** A receiver of the input server, connected again (for up to 30 s) when reconnection is on; null when it is off
 *  or the server did not come back. */
std::unique_ptr<live::FrameReceiver> Reconnected(const LiveSettings & settings)
{
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (settings.reconnect && !StopRequested && std::chrono::steady_clock::now() < deadline)
  {
    try
    {
      auto receiver = std::make_unique<live::FrameReceiver>(settings.input);
      std::cerr << "connected to " << settings.input.host << ':' << settings.input.port << std::endl;
      return receiver;
    }
    catch (const std::runtime_error &)
    {
      std::this_thread::sleep_for(500ms);
    }
  }
  return nullptr;
}

/** The per-frame work: registration to the reference from the previous field, warp, tracked point, breathing,
 *  and the messages that serve them. */
class LiveCompensation
{
public:
  explicit LiveCompensation(const LiveSettings & settings)
    : m_Settings(settings)
    , m_Method(CreateRegistrationMethod(settings.method, settings.registration))
    , m_Respiration(settings.windowSeconds)
  {}

  /** The frame's results, or none for a frame before the reference or on another grid than the reference's. */
  std::vector<igtl::MessageBase::Pointer> Process(const live::ReceivedFrame & frame)
  {
    if (!m_Reference)
    {
      if (m_Skipped++ < m_Settings.referenceFrame)
      {
        return {};
      }
      m_Reference = frame.image;
      m_TrackPoint = m_Settings.trackPoint ? *m_Settings.trackPoint : GridCentre(m_Reference);
      CheckPointInside(m_Reference, m_TrackPoint);
    }
    else if (frame.image->GetLargestPossibleRegion() != m_Reference->GetLargestPossibleRegion())
    {
      std::cerr << "skipped a frame of another size than the reference's" << std::endl;
      return {};
    }
    // The frame after the reference starts from zero, as the offline module's first frame does.
    const bool reference = frame.image == m_Reference;
    const DisplacementFieldType::Pointer field =
      reference ? ZeroField() : m_Method->Register(m_Reference, frame.image, m_Previous);
    m_Previous = reference ? nullptr : field;
    const ImageType::Pointer compensated = reference ? frame.image : WarpFrame(frame.image, field);

    auto interpolator = itk::VectorLinearInterpolateImageFunction<DisplacementFieldType, double>::New();
    interpolator->SetInputImage(field);
    const auto tracked = interpolator->Evaluate(m_TrackPoint);
    VectorType displacement;
    displacement[0] = static_cast<float>(tracked[0]);
    displacement[1] = static_cast<float>(tracked[1]);

    DisplacementFieldSequence one;
    one.fields.push_back(field);
    const double time = FrameTime(frame);
    m_Respiration.Add(time, RespiratorySignal(one, RespiratorySignalMethod::MeanAxial).front());
    const RespirationEstimate breathing = m_Respiration.Estimate();
    char text[128];
    std::snprintf(text, sizeof(text), "rate=%.2f;phase=%.3f;confidence=%.3f", breathing.rate, breathing.phase,
                  breathing.confidence);

    m_Compensated.frames.push_back(compensated);
    m_Compensated.timestamps.push_back(time);
    m_Fields.fields.push_back(field);
    m_Fields.timestamps.push_back(time);
    return { live::ToImageMessage(compensated, frame, "Compensated").GetPointer(),
             live::ToImageMessage(field, frame, "Displacement").GetPointer(),
             live::ToTranslationMessage(displacement, "TrackedPoint", frame.timestamp).GetPointer(),
             live::ToStringMessage(text, "Respiration", frame.timestamp).GetPointer() };
  }

  std::size_t Processed() const { return m_Compensated.frames.size(); }
  const ImageSequence & Compensated() const { return m_Compensated; }
  const DisplacementFieldSequence & Fields() const { return m_Fields; }

private:
  /** The frame's time stamp, or its arrival where the stream gives none that increases. */
  double FrameTime(const live::ReceivedFrame & frame)
  {
    const double arrival = std::chrono::duration<double>(frame.arrival - m_Start).count();
    const double time = m_Compensated.timestamps.empty() || frame.timestamp > m_Compensated.timestamps.back()
                          ? frame.timestamp
                          : m_Compensated.timestamps.back() + std::max(1e-3, arrival - m_LastArrival);
    m_LastArrival = arrival;
    return time;
  }

  DisplacementFieldType::Pointer ZeroField() const
  {
    auto field = DisplacementFieldType::New();
    field->CopyInformation(m_Reference);
    field->SetRegions(m_Reference->GetLargestPossibleRegion());
    field->Allocate();
    field->FillBuffer(VectorType(0.0f));
    return field;
  }

  const LiveSettings & m_Settings;
  std::unique_ptr<RegistrationMethod> m_Method;
  SlidingRespiration m_Respiration;
  std::size_t m_Skipped = 0;
  ImageType::Pointer m_Reference;
  DisplacementFieldType::Pointer m_Previous;
  itk::Point<double, 2> m_TrackPoint;
  ImageSequence m_Compensated;
  DisplacementFieldSequence m_Fields;
  std::chrono::steady_clock::time_point m_Start = std::chrono::steady_clock::now();
  double m_LastArrival = 0.0;
};

} // namespace

int main(int argc, char * argv[])
{
  return cli::RunModule(LiveRespiratoryMotionCompensationXML, argc, argv, [](cli::Arguments & a) {
    const LiveSettings settings = ReadSettings(a);
    if (settings.registration.uraft.threads > 0)
    {
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(settings.registration.uraft.threads);
    }
    std::signal(SIGINT, [](int) { StopRequested = true; });
    std::signal(SIGTERM, [](int) { StopRequested = true; });

    // Load, serve, connect.
    LiveCompensation compensation(settings);
    live::ResultServer results(settings.outputPort);
    std::cout << "serving results on port " << results.Port() << std::endl;
    std::unique_ptr<live::FrameReceiver> receiver;
    try
    {
      receiver = std::make_unique<live::FrameReceiver>(settings.input);
    }
    catch (const std::runtime_error &)
    {
      receiver = Reconnected(settings); // a server that is still starting
      if (!receiver)
      {
        throw;
      }
    }
    std::size_t received = 0, dropped = 0, rejected = 0;
    const auto count = [&](const live::FrameReceiver & ended) { // a connection's counts, before the next one
      received += ended.FramesReceived();
      dropped += ended.FramesDropped();
      rejected += ended.MessagesRejected();
    };
    std::vector<double> latencies;

    // Process the buffered frames, until the frames wanted are done, the input ends or a signal stops the run.
    while (!StopRequested && (settings.maximumFrames == 0 || compensation.Processed() < settings.maximumFrames))
    {
      auto frame = receiver->TakeNext(200ms);
      for (const std::string & event : receiver->TakeEvents())
      {
        std::cerr << event << std::endl;
      }
      if (!frame)
      {
        if (receiver->Ended())
        {
          count(*receiver);
          receiver = Reconnected(settings);
          if (!receiver)
          {
            break;
          }
        }
        continue;
      }
      const auto messages = compensation.Process(*frame);
      if (!messages.empty())
      {
        results.Broadcast(messages);
        latencies.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - frame->arrival).count());
      }
    }
    if (receiver)
    {
      count(*receiver);
    }

    // Record, and report.
    if (a.HasValue("outputSequence") && compensation.Processed() > 0)
    {
      WriteSequence(compensation.Compensated(), a.GetString("outputSequence"));
    }
    if (a.HasValue("outputDisplacementFieldSequence") && compensation.Processed() > 0)
    {
      WriteDisplacementFieldSequence(compensation.Fields(), a.GetString("outputDisplacementFieldSequence"));
    }
    std::cout << "frames received " << received << ", processed " << compensation.Processed() << ", dropped "
              << dropped << "; latency p50 " << Percentile(latencies, 0.5) << " ms, p95 " << Percentile(latencies, 0.95)
              << " ms, p99 " << Percentile(latencies, 0.99) << " ms" << std::endl;
    a.SetReturnValue("framesReceived", static_cast<double>(received));
    a.SetReturnValue("framesProcessed", static_cast<double>(compensation.Processed()));
    a.SetReturnValue("framesDropped", static_cast<double>(dropped));
    a.SetReturnValue("messagesRejected", static_cast<double>(rejected));
    a.SetReturnValue("latencyP50", Percentile(latencies, 0.5));
    a.SetReturnValue("latencyP95", Percentile(latencies, 0.95));
    a.SetReturnValue("latencyP99", Percentile(latencies, 0.99));
    return 0;
  });
}

#include "SimulateRespiratoryUltrasoundXMLDescription.h"

#include "uraftCommandLine.h"
#include "uraftRespiratorySimulation.h"
#include "uraftSequenceIO.h"

#include <iostream>

int
main(int argc, char * argv[])
{
  return uraft::cli::RunModule(SimulateRespiratoryUltrasoundXML, argc, argv, [](uraft::cli::Arguments & a) {
    const bool writeSequence = a.HasValue("outputSequence");
    const bool writeFields = a.HasValue("outputDisplacementFieldSequence");
    if (!writeSequence && !writeFields)
    {
      throw uraft::cli::UsageError("nothing to write: give --outputSequence and/or --outputDisplacementFieldSequence");
    }
    const std::vector<int> size = a.GetIntVector("size");
    if (size.size() != 2 || size[0] < 2 || size[1] < 2)
    {
      throw uraft::cli::UsageError("--size needs two values of at least 2 (width,height)");
    }
    uraft::RespiratorySimulationParameters p;
    p.width = static_cast<unsigned>(size[0]);
    p.height = static_cast<unsigned>(size[1]);
    p.spacing = a.GetDouble("spacing");
    p.tissue = uraft::TissueFromString(a.GetString("tissue"));
    p.numberOfFrames = static_cast<unsigned>(a.GetInt("numberOfFrames"));
    p.frameRate = a.GetDouble("frameRate");
    p.respirationRate = a.GetDouble("respirationRate");
    p.amplitude = a.GetDouble("amplitude");
    p.cycleVariability = a.GetDouble("cycleVariability");
    p.outOfPlane = a.GetDouble("outOfPlane");
    p.seed = static_cast<std::uint64_t>(a.GetInt("seed"));

    const uraft::RespiratorySimulation simulation = uraft::SimulateRespiratoryUltrasound(p);
    if (writeSequence)
    {
      uraft::WriteSequence(simulation.sequence, a.GetString("outputSequence"), true);
    }
    if (writeFields)
    {
      uraft::WriteDisplacementFieldSequence(simulation.groundTruth, a.GetString("outputDisplacementFieldSequence"));
    }
    std::cout << "True respiration rate: " << simulation.respirationRate << " breaths/min" << std::endl;
    a.SetReturnValue("trueRespirationRate", simulation.respirationRate);
    return 0;
  });
}

#ifndef RespiratoryMotionCompensationReport_h
#define RespiratoryMotionCompensationReport_h

#include "uraftMotionCompensation.h"

#include <filesystem>
#include <string>
#include <vector>

namespace uraft::report
{

/** The PNG files WriteReport writes, in order. */
std::vector<std::string> ReportFileNames();

/** Writes the report's PNG plots into `folder` (created if needed), each atomically: tracked-point and frame-mean
 *  displacement over time before and after compensation, the spectrum with its peak and band, the dominant
 *  frequency map, and the reference, original and compensated frames side by side (the frame of largest motion,
 *  CompensationMeasures::largestMotion). */
void WriteReport(const CompensationMeasures & result,
                 const CompensationParameters & parameters, const std::filesystem::path & folder);

} // namespace uraft::report

#endif

#ifndef uraftURAFTSettingsArguments_h
#define uraftURAFTSettingsArguments_h

#include "uraftCommandLine.h"
#include "uraftURAFTSettings.h"

#include <array>
#include <string_view>

namespace uraft::cli
{

/** The parameters of the U-RAFT block that every module registering with the network declares in its XML, with
 *  the same names, types and defaults. */
inline constexpr std::array<std::string_view, 11> URAFTSettingsParameters{
  "model", "device", "threads", "iterations", "skipZeroMotionCalibration", "skipFineUpdate",
  "precision", "networkScale", "residualPasses", "fieldRefinement", "disPreset"
};

/** The settings a module's U-RAFT block gives, checked (URAFTSettings::Resolve); throws UsageError for a value
 *  out of range or a name the refinement or precision does not know. */
URAFTSettings ReadURAFTSettings(const Arguments & arguments);

} // namespace uraft::cli

#endif

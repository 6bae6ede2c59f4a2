#ifndef uraftRegistrationMethodArguments_h
#define uraftRegistrationMethodArguments_h

#include "uraftCommandLine.h"
#include "uraftRegistrationMethods.h"

#include <array>
#include <string_view>

namespace uraft::cli
{

/** The parameters, beyond the U-RAFT block (URAFTSettingsParameters), that every module choosing a registration
 *  method declares in its XML, with the same names, types and defaults: the method and the demons' settings. */
inline constexpr std::array<std::string_view, 3> RegistrationMethodParameters{ "registrationMethod",
                                                                               "fieldSmoothingSigma",
                                                                               "speckleSmoothingSigma" };

/** The settings of every method from a module's arguments: the U-RAFT block (ReadURAFTSettings) and the demons'
 *  (--iterations at every pyramid level when above 0, the field and speckle smoothing). Throws UsageError as
 *  ReadURAFTSettings does. */
RegistrationMethodSettings ReadRegistrationMethodSettings(const Arguments & arguments);

} // namespace uraft::cli

#endif

#ifndef uraftParameterValue_h
#define uraftParameterValue_h

#include "uraftModuleDescription.h"

#include <optional>
#include <string>
#include <string_view>

// Conversion and checking of parameter values (private to the library).
namespace uraft::cli
{

std::optional<long long> ParseInteger(std::string_view text); ///< whole text, optional sign
std::optional<double> ParseReal(std::string_view text);       ///< whole text, finite values only
std::optional<bool> ParseBoolean(std::string_view text);      ///< true/false, yes/no, on/off, 1/0

bool IsEnumeration(const ParameterDescription & parameter);
/** How messages name a parameter: "--longflag", "-f", "<name>" for index parameters. */
std::string DisplayName(const ParameterDescription & parameter);
/** Checks `value` against the parameter's type, constraints and enumeration, and returns it normalised
 *  (booleans become "true"/"false", enumerations the element as declared). Throws UsageError. */
std::string CheckValue(const ParameterDescription & parameter, const std::string & value);

} // namespace uraft::cli

#endif

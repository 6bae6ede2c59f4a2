#ifndef uraftRegistrationMethodFactories_h
#define uraftRegistrationMethodFactories_h

// The registry's methods, one source file each (private to this library).

#include "uraftRegistrationMethods.h"

#include <filesystem>
#include <string>

namespace uraft
{

std::unique_ptr<RegistrationMethod> CreateURAFTMethod(const RegistrationMethodSettings & settings);
std::unique_ptr<RegistrationMethod> CreateDemonsMethod(const DemonsParameters & parameters);
std::unique_ptr<RegistrationMethod> CreateDISMethod();
std::unique_ptr<RegistrationMethod> CreateFarnebackMethod();
std::unique_ptr<RegistrationMethod> CreateElastixMethod(const RegistrationMethodSettings & settings);

/** Why elastix cannot run here ("" when it can). */
std::string ElastixUnavailability();

} // namespace uraft

#endif

#include "uraftInferencePrecision.h"

#include <stdexcept>

namespace uraft
{

InferencePrecision
ParseInferencePrecision(const std::string & name)
{
  if (name == "auto")
  {
    return InferencePrecision::Auto;
  }
  if (name == "float32")
  {
    return InferencePrecision::Float32;
  }
  if (name == "bfloat16")
  {
    return InferencePrecision::BFloat16;
  }
  throw std::invalid_argument("unknown precision '" + name + "' (expected auto, float32 or bfloat16)");
}

std::string
ToString(InferencePrecision precision)
{
  switch (precision)
  {
    case InferencePrecision::Float32:
      return "float32";
    case InferencePrecision::BFloat16:
      return "bfloat16";
    case InferencePrecision::Auto:
      break;
  }
  return "auto";
}

bool
CPUHasNativeBFloat16()
{
#if defined(__x86_64__) && defined(__GNUC__)
  return __builtin_cpu_supports("avx512bf16");
#else
  return false;
#endif
}

} // namespace uraft

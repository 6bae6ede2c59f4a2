#ifndef uraftInferencePrecision_h
#define uraftInferencePrecision_h

#include <string>

namespace uraft
{

/** Arithmetic of the network at inference. BFloat16 runs it under LibTorch's CPU autocast: convolutions and
 *  matrix products (the correlation's too) in bfloat16 through oneDNN, accumulating in float; sampling, additions,
 *  the encodings kept between frames and the output flow in float. Auto picks BFloat16 on a CPU that computes it
 *  natively (AVX-512 BF16) and Float32 elsewhere, where bfloat16 is emulated and slower. */
enum class InferencePrecision
{
  Auto,
  Float32,
  BFloat16
};

/** "auto", "float32" or "bfloat16"; throws std::invalid_argument otherwise. */
InferencePrecision ParseInferencePrecision(const std::string & name);
std::string ToString(InferencePrecision precision);

/** Whether this CPU computes bfloat16 natively (x86-64 AVX-512 BF16). */
bool CPUHasNativeBFloat16();

} // namespace uraft

#endif

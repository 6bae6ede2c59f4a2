#ifndef uraftSimulationRandom_h
#define uraftSimulationRandom_h

#include <cmath>
#include <cstdint>
#include <random>

namespace uraft::simulation
{

/** Mixes a seed with a stream index into an independent seed (SplitMix64 finaliser). */
inline std::uint64_t
DeriveSeed(std::uint64_t seed, std::uint64_t stream)
{
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/** Random numbers whose sequence depends only on the seed (the standard distributions are implementation-defined,
 *  these are not). */
class Random
{
public:
  explicit Random(std::uint64_t seed)
    : m_Engine(seed)
  {}

  /** Uniform in [0, 1). */
  double
  Uniform()
  {
    return static_cast<double>(m_Engine() >> 11) * 0x1.0p-53;
  }
  double
  Uniform(double low, double high)
  {
    return low + (high - low) * Uniform();
  }
  /** Standard normal (Box-Muller). */
  double
  Normal()
  {
    if (m_HasSpare)
    {
      m_HasSpare = false;
      return m_Spare;
    }
    const double u1 = 1.0 - Uniform(); // (0, 1]
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 6.283185307179586 * u2;
    m_Spare = radius * std::sin(angle);
    m_HasSpare = true;
    return radius * std::cos(angle);
  }
  /** Approximately standard normal (sum of four uniforms), from a single draw of the engine; fast. */
  float
  FastNormal()
  {
    const std::uint64_t bits = m_Engine();
    const auto sum = static_cast<float>((bits & 0xFFFF) + ((bits >> 16) & 0xFFFF) + ((bits >> 32) & 0xFFFF) +
                                        (bits >> 48));
    constexpr float scale = 1.7320508f / 65536.0f; // sqrt(3): unit variance
    return (sum - 2.0f * 65535.0f) * scale;
  }
  std::uint64_t
  Next()
  {
    return m_Engine();
  }

private:
  std::mt19937_64 m_Engine;
  double m_Spare = 0.0;
  bool m_HasSpare = false;
};

} // namespace uraft::simulation

#endif

#include "uraftTissuePhantom.h"

#include "uraftSimulationRandom.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uraft::simulation
{
namespace
{

constexpr double TwoPi = 6.283185307179586;

/** A curve of `amplitude` (mm, roughly the largest excursion) with wavelengths between `shortest` and 3x that. */
Wave
RandomWave(Random & random, double amplitude, double shortest)
{
  Wave wave;
  for (std::size_t i = 0; i < 3; ++i)
  {
    const double wavelength = shortest * random.Uniform(1.0, 3.0);
    wave.wavenumber[i] = TwoPi / wavelength;
    wave.phase[i] = random.Uniform(0.0, TwoPi);
    wave.amplitude[i] = amplitude / 3.0 * random.Uniform(0.5, 1.5);
  }
  return wave;
}

double
SmoothStep(double edge0, double edge1, double value)
{
  const double t = std::clamp((value - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

} // namespace

double
Wave::operator()(double x) const
{
  if (!m_Table.empty())
  {
    const double position = (x - m_Start) * m_InverseStep;
    if (position >= 0.0 && position < static_cast<double>(m_Table.size() - 1))
    {
      const auto index = static_cast<std::size_t>(position);
      const double weight = position - static_cast<double>(index);
      return m_Table[index] + weight * (m_Table[index + 1] - m_Table[index]);
    }
  }
  return Evaluate(x);
}

void
Wave::Tabulate(double start, double stop, double step)
{
  m_Table.clear();
  const auto count = static_cast<std::size_t>(std::ceil((stop - start) / step)) + 2;
  m_Table.reserve(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    m_Table.push_back(Evaluate(start + static_cast<double>(i) * step));
  }
  m_Start = start;
  m_InverseStep = 1.0 / step;
}

double
Wave::Evaluate(double x) const
{
  double value = 0.0;
  for (std::size_t i = 0; i < 3; ++i)
  {
    value += amplitude[i] * std::sin(wavenumber[i] * x + phase[i]);
  }
  return value;
}

TissuePhantom::TissuePhantom(Tissue tissue, double width, double depth, std::uint64_t seed)
  : m_Tissue(tissue)
  , m_Width(width)
  , m_Depth(depth)
{
  Random random(DeriveSeed(seed, 101));
  const double D = depth;
  const double jitter = 0.08; // relative variation of layer depths between seeds
  auto at = [&](double fraction) { return D * fraction * (1.0 + jitter * (2.0 * random.Uniform() - 1.0)); };
  const double skin = std::min(1.2, 0.05 * D);

  // Skin, fat and muscle, common to both presets.
  m_Layers.push_back({ 0.0, Wave{}, 1.7, 0.0 });                                         // skin (dermis)
  m_Layers.push_back({ skin, RandomWave(random, 0.15, 8.0), 0.35, 0.0 });               // subcutaneous fat
  m_Striation = RandomWave(random, 0.6, 12.0);
  if (tissue == Tissue::Lung)
  {
    const double fat = at(0.13);
    const double pleura = 0.40 * D * (1.0 + 0.5 * jitter * (2.0 * random.Uniform() - 1.0));
    m_Layers.push_back({ fat, RandomWave(random, 0.4, 10.0), 0.85, 0.55 }); // chest-wall muscles
    m_Lines.push_back({ fat, m_Layers.back().wave, 0.35, 2.6 });            // superficial fascia
    const double intercostal = 0.5 * (fat + pleura) * (1.0 + 0.1 * (2.0 * random.Uniform() - 1.0));
    m_Lines.push_back({ intercostal, RandomWave(random, 0.3, 10.0), 0.3, 2.0 }); // fascia between muscles
    m_Lines.push_back({ pleura - 1.0, RandomWave(random, 0.15, 12.0), 0.35, 1.6 }); // endothoracic fascia
    Interface pleuralLine;
    pleuralLine.depth = pleura;
    pleuralLine.wave = RandomWave(random, 0.25, 15.0);
    pleuralLine.echo = 25.0;
    pleuralLine.reverberates = true;
    m_Interfaces.push_back(pleuralLine);
    m_Lines.push_back({ pleura + 0.1, pleuralLine.wave, 0.45, 4.0 }); // the pleural band itself
    m_Layers.push_back({ pleura, pleuralLine.wave, 0.18, 0.0 });      // aerated lung: faint haze under the pleura
  }
  else
  {
    const double fat = at(0.08);
    const double capsule = at(0.18);
    m_Layers.push_back({ fat, RandomWave(random, 0.4, 10.0), 0.85, 0.5 }); // abdominal wall muscles
    m_Lines.push_back({ fat, m_Layers.back().wave, 0.35, 2.4 });
    Interface liverCapsule;
    liverCapsule.depth = capsule;
    liverCapsule.wave = RandomWave(random, 0.6, 14.0);
    liverCapsule.echo = 5.0;
    m_Interfaces.push_back(liverCapsule);
    m_Layers.push_back({ capsule, liverCapsule.wave, 1.0, 0.0 }); // parenchyma
    m_Texture = RandomWave(random, 0.25, 6.0);
    m_TextureZ = RandomWave(random, 0.25, 6.0);

    // A few round or elliptic vessels, not overlapping, fully inside the parenchyma.
    const double scale = std::clamp(D / 50.0, 0.4, 1.5);
    const int count = 3 + static_cast<int>(random.Uniform() * 3.0);
    for (int attempt = 0; attempt < 200 && static_cast<int>(m_Vessels.size()) < count; ++attempt)
    {
      Vessel vessel;
      vessel.a = scale * random.Uniform(1.5, 4.5);
      vessel.b = vessel.a / random.Uniform(1.0, 1.8);
      const double angle = random.Uniform(0.0, TwoPi / 2.0);
      vessel.cosAngle = std::cos(angle);
      vessel.sinAngle = std::sin(angle);
      vessel.x = random.Uniform(0.1 * width, 0.9 * width);
      vessel.z = random.Uniform(capsule + vessel.a + 2.0, 0.92 * D - vessel.a);
      vessel.wall = random.Uniform() < 0.5 ? 3.0 : 0.0; // portal veins have bright walls, hepatic veins not
      bool free = vessel.z > capsule + vessel.a + 1.0;
      for (const auto & other : m_Vessels)
      {
        free = free && std::hypot(vessel.x - other.x, vessel.z - other.z) > vessel.a + other.a + 1.5;
      }
      if (free)
      {
        m_Vessels.push_back(vessel);
      }
    }
  }
  TabulateCurves();
}

void
TissuePhantom::TabulateCurves()
{
  // Curves are evaluated at lateral positions and at oblique combinations of x and z within the tissue.
  const double extent = 2.0 * std::max(m_Width, m_Depth) + 60.0;
  const double start = -extent;
  const double stop = extent;
  const double step = 0.02;
  for (auto & layer : m_Layers)
  {
    layer.wave.Tabulate(start, stop, step);
  }
  for (auto & line : m_Lines)
  {
    line.wave.Tabulate(start, stop, step);
  }
  for (auto & interface : m_Interfaces)
  {
    interface.wave.Tabulate(start, stop, step);
  }
  m_Texture.Tabulate(start, stop, step);
  m_TextureZ.Tabulate(start, stop, step);
  m_Striation.Tabulate(start, stop, step);
}

double
TissuePhantom::LayerEcho(double x, double z) const
{
  if (z < 0.0)
  {
    return 0.0; // coupling gel
  }
  const Layer * layer = &m_Layers.front();
  for (const auto & candidate : m_Layers)
  {
    if (z >= candidate.top + candidate.wave(x))
    {
      layer = &candidate;
    }
  }
  double echo = layer->echo;
  if (layer->striation > 0.0)
  {
    // Fibre bundles: oblique bright bands about 1 mm apart.
    const double band = std::sin(TwoPi * (z + 0.06 * x + m_Striation(x)) / 1.1);
    echo *= 1.0 + layer->striation * band * std::abs(band);
  }
  return echo;
}

double
TissuePhantom::Echogenicity(double x, double z) const
{
  double echo = LayerEcho(x, z);
  for (const auto & line : m_Lines)
  {
    const double distance = std::abs(z - line.depth - line.wave(x));
    if (distance < line.thickness)
    {
      const double weight = 1.0 - SmoothStep(0.5 * line.thickness, line.thickness, distance);
      echo = echo + weight * (line.echo - echo);
    }
  }
  if (m_Tissue == Tissue::Liver && !m_Interfaces.empty() && z > m_Interfaces.front().Depth(x))
  {
    echo *= 1.0 + m_Texture(x + 0.3 * z) + m_TextureZ(z - 0.2 * x);
    for (const auto & vessel : m_Vessels)
    {
      const double dx = x - vessel.x;
      const double dz = z - vessel.z;
      const double u = (vessel.cosAngle * dx + vessel.sinAngle * dz) / vessel.a;
      const double v = (-vessel.sinAngle * dx + vessel.cosAngle * dz) / vessel.b;
      const double r = std::sqrt(u * u + v * v); // 1 on the lumen boundary
      const double edge = 0.25 / vessel.b;       // ~0.25 mm transition
      if (r < 1.0 + 4.0 * edge)
      {
        const double lumen = 1.0 - SmoothStep(1.0 - edge, 1.0 + edge, r);
        echo = echo * (1.0 - lumen) + 0.02 * lumen;
        if (vessel.wall > 0.0)
        {
          const double wall = std::exp(-0.5 * std::pow((r - 1.0 - 1.5 * edge) / edge, 2.0));
          echo += wall * vessel.wall;
        }
      }
      else if (dz > 0.0 && std::abs(dx) < vessel.a)
      {
        // Posterior enhancement: less attenuation through the blood column above.
        echo *= 1.0 + 0.25 * (1.0 - std::pow(dx / vessel.a, 2.0));
      }
    }
  }
  return std::max(echo, 0.0);
}

double
TissuePhantom::PleuraDepth(double x) const
{
  for (const auto & interface : m_Interfaces)
  {
    if (interface.reverberates)
    {
      return interface.Depth(x);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

} // namespace uraft::simulation

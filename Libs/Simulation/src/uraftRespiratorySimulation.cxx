#include "uraftRespiratorySimulation.h"

#include "uraftSimulationRandom.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <memory>
#include <cmath>
#include <stdexcept>

namespace uraft
{

using simulation::DeriveSeed;
using simulation::Random;

namespace
{

constexpr double Pi = 3.141592653589793;

double
ClampedNormal(Random & random)
{
  return std::clamp(random.Normal(), -3.0, 3.0);
}

/** A smooth random field of zero mean: three plane waves of wavelengths between 1.5x and 3x `size`. */
struct SmoothModulation
{
  std::array<double, 3> kx{}, kz{}, phase{}, amplitude{};

  SmoothModulation(Random & random, double size, double strength)
  {
    for (std::size_t i = 0; i < 3; ++i)
    {
      const double k = 2.0 * Pi / (size * random.Uniform(1.5, 3.0));
      const double angle = random.Uniform(0.0, 2.0 * Pi);
      kx[i] = k * std::cos(angle);
      kz[i] = k * std::sin(angle);
      phase[i] = random.Uniform(0.0, 2.0 * Pi);
      amplitude[i] = strength / 3.0 * random.Uniform(0.5, 1.5);
    }
  }
  double
  operator()(double x, double z) const
  {
    double value = 0.0;
    for (std::size_t i = 0; i < 3; ++i)
    {
      value += amplitude[i] * std::sin(kx[i] * x + kz[i] * z + phase[i]);
    }
    return value;
  }
};

/** Spatial pattern U of the respiratory motion in probe coordinates (mm per unit depth of breath, before
 *  normalisation): axial motion growing with depth (the probe rides on the skin), a smaller lateral component, both
 *  smoothly modulated, and for the lung a lateral slide of everything under the pleura. */
class RespiratoryMotionPattern
{
public:
  RespiratoryMotionPattern(const RespiratorySimulationParameters & p, const UltrasoundSimulator & simulator)
    : m_Depth((p.height - 1) * p.spacing)
    , m_Lateral(p.lateralMotion)
    , m_Sliding(p.tissue == Tissue::Lung ? p.lungSliding : 0.0)
    , m_Simulator(simulator)
  {
    Random random(DeriveSeed(p.seed, 301));
    const double size = std::max(p.width, p.height) * p.spacing;
    m_Axial = std::make_unique<SmoothModulation>(random, size, 0.12);
    m_LateralModulation = std::make_unique<SmoothModulation>(random, size, 0.3);
    m_LateralSign = random.Uniform() < 0.5 ? -1.0 : 1.0;
    m_SlidingSign = random.Uniform() < 0.5 ? -1.0 : 1.0;
  }

  void
  Evaluate(double x, double z, double & ux, double & uz) const
  {
    const double w = std::max(z, 0.0) / m_Depth;
    uz = w * (1.0 + (*m_Axial)(x, z));
    ux = m_LateralSign * m_Lateral * w * (1.0 + (*m_LateralModulation)(x, z));
    if (m_Sliding > 0.0)
    {
      // Visceral pleura and lung slide along the parietal pleura: a shear layer of ~0.8 mm.
      const double t = std::clamp((z - m_Simulator.PleuraDepth(x)) / 0.8 + 0.5, 0.0, 1.0);
      ux += m_SlidingSign * m_Sliding * t * t * (3.0 - 2.0 * t);
    }
  }

private:
  double m_Depth;
  double m_Lateral;
  double m_Sliding;
  const UltrasoundSimulator & m_Simulator;
  std::unique_ptr<SmoothModulation> m_Axial;
  std::unique_ptr<SmoothModulation> m_LateralModulation;
  double m_LateralSign = 1.0;
  double m_SlidingSign = 1.0;
};

/** The pattern sampled on `field`'s grid as physical vectors (not normalised); returns the largest magnitude over
 *  the points of `field` that fall in the view. */
void
SamplePattern(const RespiratoryMotionPattern & pattern, const UltrasoundSimulatorParameters & p,
              DisplacementFieldType * field)
{
  Eigen::Matrix2d direction;
  direction << p.direction[0][0], p.direction[0][1], p.direction[1][0], p.direction[1][1];
  const Eigen::Matrix2d toProbe = direction.inverse();
  const Eigen::Vector2d origin(p.origin[0], p.origin[1]);
  const auto size = field->GetBufferedRegion().GetSize();
  const auto start = field->GetBufferedRegion().GetIndex();
  VectorType * data = field->GetBufferPointer();
  for (itk::SizeValueType y = 0; y < size[1]; ++y)
  {
    for (itk::SizeValueType x = 0; x < size[0]; ++x)
    {
      itk::Index<2> index = { { start[0] + static_cast<itk::IndexValueType>(x),
                                start[1] + static_cast<itk::IndexValueType>(y) } };
      ImageType::PointType point;
      field->TransformIndexToPhysicalPoint(index, point);
      const Eigen::Vector2d probe = toProbe * (Eigen::Vector2d(point[0], point[1]) - origin);
      double ux = 0.0;
      double uz = 0.0;
      pattern.Evaluate(probe(0), probe(1), ux, uz);
      const Eigen::Vector2d physical = direction * Eigen::Vector2d(ux, uz);
      VectorType & vector = data[y * size[0] + x];
      vector[0] = static_cast<float>(physical(0));
      vector[1] = static_cast<float>(physical(1));
    }
  }
}

DisplacementFieldType::Pointer
ScaledCopy(const DisplacementFieldType * pattern, double scale)
{
  auto field = DisplacementFieldType::New();
  field->CopyInformation(pattern);
  field->SetRegions(pattern->GetBufferedRegion());
  field->Allocate();
  const std::size_t count = pattern->GetBufferedRegion().GetNumberOfPixels();
  const VectorType * in = pattern->GetBufferPointer();
  VectorType * out = field->GetBufferPointer();
  const auto factor = static_cast<float>(scale);
  for (std::size_t i = 0; i < count; ++i)
  {
    out[i][0] = factor * in[i][0];
    out[i][1] = factor * in[i][1];
  }
  return field;
}

} // namespace

// ---- BreathingSignal

BreathingSignal::BreathingSignal(double rate, double amplitude, double variability, unsigned exponent,
                                 double startPhase, double duration, std::uint64_t seed)
  : m_Exponent(std::max(1u, exponent))
{
  if (!(rate > 0.0) || amplitude < 0.0 || variability < 0.0 || duration < 0.0)
  {
    throw std::invalid_argument("BreathingSignal: needs a positive rate and non-negative amplitude, variability "
                                "and duration");
  }
  Random random(DeriveSeed(seed, 401));
  const double period = 60.0 / rate;
  auto draw = [&]() {
    Cycle cycle;
    cycle.period = period * std::clamp(1.0 + variability * ClampedNormal(random), 0.5, 1.5);
    cycle.amplitude = amplitude * std::clamp(1.0 + variability * ClampedNormal(random), 0.5, 1.5);
    return cycle;
  };
  Cycle first = draw();
  first.start = -std::clamp(startPhase, 0.0, 0.999999) * first.period;
  m_Cycles.push_back(first);
  while (m_Cycles.back().start + m_Cycles.back().period <= duration)
  {
    Cycle next = draw();
    next.start = m_Cycles.back().start + m_Cycles.back().period;
    m_Cycles.push_back(next);
  }
}

const BreathingSignal::Cycle &
BreathingSignal::CycleAt(double t) const
{
  auto it = std::upper_bound(m_Cycles.begin(), m_Cycles.end(), t,
                             [](double time, const Cycle & cycle) { return time < cycle.start; });
  return it == m_Cycles.begin() ? m_Cycles.front() : *(it - 1);
}

double
BreathingSignal::Phase(double t) const
{
  const Cycle & cycle = CycleAt(t);
  const auto index = static_cast<double>(&cycle - m_Cycles.data());
  return index + (t - cycle.start) / cycle.period;
}

double
BreathingSignal::Value(double t) const
{
  const Cycle & cycle = CycleAt(t);
  const double theta = (t - cycle.start) / cycle.period;
  const double s = std::sin(Pi * theta);
  return cycle.amplitude * std::pow(s * s, static_cast<double>(m_Exponent));
}

double
BreathingSignal::MeanRate(double t0, double t1) const
{
  if (t1 <= t0)
  {
    return 60.0 / CycleAt(t0).period;
  }
  return 60.0 * (Phase(t1) - Phase(t0)) / (t1 - t0);
}

// ---- Sequence

RespiratorySimulation
SimulateRespiratoryUltrasound(const RespiratorySimulationParameters & p)
{
  if (p.numberOfFrames < 1 || !(p.frameRate > 0.0) || !(p.respirationRate > 0.0) || p.amplitude < 0.0 ||
      p.cycleVariability < 0.0 || p.outOfPlane < 0.0 || p.outOfPlane > 1.0)
  {
    throw std::invalid_argument("SimulateRespiratoryUltrasound: needs frames >= 1, positive frame and respiration "
                                "rates, amplitude >= 0, variability >= 0 and out-of-plane in [0, 1]");
  }
  // Tissue beyond the view that the motion can bring into it.
  UltrasoundSimulatorParameters imaging = p;
  imaging.margin = std::max(p.margin, 1.6 * p.amplitude * (1.0 + p.lateralMotion + p.lungSliding) + 1.0);
  const UltrasoundSimulator simulator(imaging);

  const double duration = (p.numberOfFrames - 1) / p.frameRate;
  Random random(DeriveSeed(p.seed, 302));
  const double startPhase = p.startPhase >= 0.0 ? p.startPhase : random.Uniform();
  const BreathingSignal breathing(p.respirationRate, 1.0, p.cycleVariability, p.breathingExponent, startPhase,
                                  duration, p.seed);

  // Motion pattern on the view grid (ground truth) and on the whole simulated tissue, normalised on the view.
  const RespiratoryMotionPattern pattern(p, simulator);
  auto viewPattern = DisplacementFieldType::New();
  {
    const auto grid = simulator.MakeImageGrid();
    viewPattern->CopyInformation(grid);
    viewPattern->SetRegions(grid->GetLargestPossibleRegion());
    viewPattern->Allocate();
  }
  SamplePattern(pattern, p, viewPattern);
  auto tissuePattern = simulator.MakeSimulationGrid();
  SamplePattern(pattern, p, tissuePattern);
  double largest = 0.0;
  {
    const std::size_t count = viewPattern->GetBufferedRegion().GetNumberOfPixels();
    for (std::size_t i = 0; i < count; ++i)
    {
      largest = std::max(largest, static_cast<double>(viewPattern->GetBufferPointer()[i].GetNorm()));
    }
  }
  const double normalisation = largest > 0.0 ? p.amplitude / largest : 0.0;

  RespiratorySimulation result;
  const double reference = breathing.Value(0.0);
  for (unsigned i = 0; i < p.numberOfFrames; ++i)
  {
    const double t = i / p.frameRate;
    const double depth = breathing.Value(t);
    const double relative = depth - reference;
    const double scale = normalisation * relative;
    DisplacementFieldType::Pointer motion = ScaledCopy(tissuePattern, scale);
    const double outOfPlane = p.outOfPlane * std::min(1.0, std::abs(relative));
    result.sequence.frames.push_back(simulator.Render(i == 0 ? nullptr : motion.GetPointer(), i, outOfPlane));
    result.sequence.timestamps.push_back(t);
    result.groundTruth.fields.push_back(ScaledCopy(viewPattern, scale));
    result.groundTruth.timestamps.push_back(t);
    result.breathing.push_back(depth);
  }
  result.respirationRate = breathing.MeanRate(0.0, duration);
  return result;
}

} // namespace uraft

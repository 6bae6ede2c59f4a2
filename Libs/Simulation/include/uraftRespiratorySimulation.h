#ifndef uraftRespiratorySimulation_h
#define uraftRespiratorySimulation_h

#include "uraftUltrasoundSimulator.h"

#include <cstdint>
#include <vector>

namespace uraft
{

/** Breathing profile after Lujan et al. (1999), z(t) = z0 - b cos^{2n}(pi t / tau - phi), written as the depth of
 *  breath B(t) = b_k sin^{2n}(pi theta) in cycle k (theta in [0, 1) is the phase within the cycle), so that B = 0 at
 *  end-exhalation and B = b_k at peak inhalation. Each cycle draws its period tau_k and amplitude b_k around the
 *  means with relative standard deviation `variability` (clamped to +-3 sigma and [0.5, 1.5] of the mean). */
class BreathingSignal
{
public:
  /** `rate` in breaths per minute; `amplitude` is the mean peak depth b; `startPhase` in [0, 1) is the cycle
   *  phase at t = 0; cycles are drawn for t in [0, duration]. */
  BreathingSignal(double rate, double amplitude, double variability, unsigned exponent, double startPhase,
                  double duration, std::uint64_t seed);

  /** Depth of breath at time t (s); 0 outside [0, duration] continues the first/last cycle. */
  double Value(double t) const;
  /** Cycles elapsed since the start of cycle 0 at time t (continuous, increasing). */
  double Phase(double t) const;
  /** Mean breathing rate (breaths/min) over [t0, t1]: elapsed cycles / elapsed time. */
  double MeanRate(double t0, double t1) const;

private:
  struct Cycle
  {
    double start;
    double period;
    double amplitude;
  };
  const Cycle & CycleAt(double t) const;

  std::vector<Cycle> m_Cycles;
  unsigned m_Exponent;
};

/** A simulated breathing B-mode sequence. The imaging settings are those of UltrasoundSimulatorParameters. */
struct RespiratorySimulationParameters : UltrasoundSimulatorParameters
{
  unsigned numberOfFrames = 240;
  double frameRate = 8.0;         ///< frames per second
  double respirationRate = 15.3;  ///< mean breaths per minute
  double amplitude = 3.0;         ///< mm: largest tissue displacement in the view at the peak of a mean breath
  double cycleVariability = 0.1;  ///< relative standard deviation of each cycle's period and amplitude
  unsigned breathingExponent = 3; ///< n of the Lujan profile (larger: longer rest at exhalation)
  double startPhase = -1.0;       ///< breathing phase of frame 0 in [0, 1); < 0: drawn from the seed
  double lateralMotion = 0.3;     ///< lateral share of the motion relative to the axial one
  double lungSliding = 0.5;       ///< lateral sliding of the lung under the pleura, relative to `amplitude`
  double outOfPlane = 0.0;        ///< 0..1: fraction of scatterers replaced at full breath (elevational motion)
};

struct RespiratorySimulation
{
  /** Frames on one grid, 0..255, time stamps i / frameRate. */
  ImageSequence sequence;
  /** For every frame i, on frame 0's grid, in mm (ITK convention): frame0(x) ~ frame_i(x + u_i(x)); u_0 = 0. */
  DisplacementFieldSequence groundTruth;
  /** Depth of breath of each frame, in units of the mean peak (0 at end-exhalation, ~1 at peak inhalation). */
  std::vector<double> breathing;
  /** True mean respiration rate of the simulated sequence (breaths/min, cycles elapsed over its duration). */
  double respirationRate = 0.0;
};

/** Simulates a free-breathing sequence. Frame 0 is the reference configuration of the tissue; frame i shows the
 *  tissue moved by the smooth respiratory deformation (mostly axial, growing with depth, some lateral; lung sliding
 *  under the pleura for Tissue::Lung) at its breathing state relative to frame 0's, an out-of-plane scatterer
 *  replacement growing with the depth of breath, and independent electronic noise. Deterministic for a seed. */
RespiratorySimulation SimulateRespiratoryUltrasound(const RespiratorySimulationParameters & parameters);

} // namespace uraft

#endif

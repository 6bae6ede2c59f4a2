#ifndef uraftURAFTSettings_h
#define uraftURAFTSettings_h

#include "uraftFieldRefinement.h"
#include "uraftInferencePrecision.h"

#include <iosfwd>
#include <memory>
#include <string>

namespace uraft
{

class FlowEstimator;

/** Every setting of a U-RAFT registration, declared once and passed as one value: to
 *  itk::URAFTImageRegistrationFilter::SetSettings, in CompensationParameters::registration, to the benchmark, and
 *  filled from a module's command line by one function. "Automatic" values are made concrete by Resolve(). */
struct URAFTSettings
{
  static constexpr double AutomaticNetworkScale = 0.0;
  static constexpr int AutomaticResidualPasses = -1;
  /** The automatic half resolution is kept only where the network still sees this many pixels on the shorter side:
   *  its 4-level correlation pyramid needs 64 (FlowEstimator pads smaller images by replication), and a 48-pixel
   *  sequence at half resolution drifted to 4.7 times its true motion. */
  static constexpr long HalfResolutionMinimumSide = 64;

  /** Model file; empty: the shipped model (DefaultModelPath). */
  std::string modelFileName;
  /** Where the network runs: "cpu", "cuda" or "cuda:N" (ParseDevice). */
  std::string device = "cpu";
  /** LibTorch intra-op threads; 0: every hardware thread. */
  int threads = 0;
  /** Refinement iterations of the update operator; 0: the model's default. */
  unsigned int iterations = 0;
  /** Iterations of a registration started from a neighbour's field, when `iterations` is 0; 0: the model's
   *  default. From a warm start one iteration is as accurate as the model's default at a fraction of the cost. */
  unsigned int warmStartIterations = 1;
  /** Subtract the network's answer for the fixed image registered to itself
   *  (FlowEstimator::SetZeroMotionCalibration). */
  bool zeroMotionCalibration = true;
  /** Run the model's fine update, where it has one and no refinement follows (see ApplyTo). */
  bool fineUpdate = true;
  /** Arithmetic of the network (InferencePrecision). */
  InferencePrecision precision = InferencePrecision::Auto;
  /** Fraction of the fixed image's resolution the network sees, in (0, 4]; AutomaticNetworkScale: one half when a
   *  full-resolution refinement or the model's fine update follows, which restores the detail, unless that leaves
   *  the network fewer than HalfResolutionMinimumSide pixels; full resolution for the network alone. */
  double networkScale = AutomaticNetworkScale;
  /** Passes of the network over what its own field leaves (FlowEstimator::SetResidualPasses); they recover the
   *  detail of the 1/8-resolution grid when no refinement follows. AutomaticResidualPasses: two for the network
   *  alone, none before a refinement or a fine update (see ApplyTo). */
  int residualPasses = AutomaticResidualPasses;
  /** The full-resolution refinement of the network's field (None: the network's own field). */
  FieldRefinementParameters fieldRefinement;
  /** Bytes the network's correlation may take; larger work is refused with a clear error. */
  double memoryBudget = 4.0e9;

  /** These settings with every automatic choice made for the refinement set. Throws std::invalid_argument for a
   *  value out of range. */
  URAFTSettings Resolve() const { return Resolve(fieldRefinement.method != FieldRefinement::None); }
  /** The same, for a registration whose field is refined or not (the filter's refiner may be set as an object), of
   *  images whose shorter side has this many pixels (0: not known, taken as large). */
  URAFTSettings Resolve(bool refined, long shorterSide = 0) const;
  /** Refinement iterations of one registration, started from a neighbour's field or not (0: the model's). */
  unsigned int IterationsFor(bool warmStarted) const;
  /** Whether a registration by this estimator, of images whose shorter side has this many pixels (0: not known,
   *  taken as large), refines its field with these settings' refinement. An automatic one gives way to the model's
   *  fine update where the model has one, fineUpdate is on and the network sees the images at half resolution or
   *  less: the fine update was trained after the half-resolution network, and on smaller images, seen at full
   *  resolution, dense inverse search was the more accurate in every case measured (Docs/Results.md). */
  bool Refines(const FlowEstimator & estimator, long shorterSide = 0) const;
  /** Gives an estimator the network's settings, resolved (Resolve()), for a registration warm-started or not, refined
   *  as Refines says. */
  void ApplyTo(FlowEstimator & estimator, bool warmStarted = false) const
  {
    ApplyTo(estimator, warmStarted, Refines(estimator));
  }
  /** The same, resolved as Resolve(refined, shorterSide) does. A model with a fine update runs it when no
   *  refinement follows, resolved as a refinement: it does the residual passes' work at a fraction of the cost. */
  void ApplyTo(FlowEstimator & estimator, bool warmStarted, bool refined, long shorterSide = 0) const;
  /** One line per setting, automatic ones with the value they resolve to, as ITK's PrintSelf. */
  void Print(std::ostream & os, const std::string & indent) const;
};

/** The settings' network (their model file, or the shipped model), loaded onto their device. Throws
 *  std::runtime_error for a missing or foreign model file or an unavailable device. */
std::shared_ptr<FlowEstimator> LoadFlowEstimator(const URAFTSettings & settings);

} // namespace uraft

#endif

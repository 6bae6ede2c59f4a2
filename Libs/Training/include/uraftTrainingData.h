#ifndef uraftTrainingData_h
#define uraftTrainingData_h

#include "uraftConfidenceTraining.h"
#include "uraftImageTypes.h"
#include "uraftKnownMotionPair.h"
#include "uraftSampleSources.h"
#include "uraftTrainingSample.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace uraft
{

/** Seeds from this value up are drawn for training; smaller seeds are held out for validation and tests. */
constexpr std::uint64_t FirstTrainingSeed = std::uint64_t{ 1 } << 40;

/** Simulated pairs: a tissue rendered at rest (fixed) and after a random smooth deformation with out-of-plane
 *  decorrelation and fresh electronic noise (moving), with the exact flow. */
struct SimulatedPairOptions
{
  int64_t size = 128; ///< square crop, a multiple of 8
  int batchSize = 4;
  double minimumSpacing = 0.15; ///< mm
  double maximumSpacing = 0.30;
  double maximumDisplacement = 3.0;  ///< mm: upper bound of a pair's peak displacement
  double minimumCorrelationLength = 4.0; ///< mm: shortest wavelength of the deformation
  double maximumCorrelationLength = 16.0;
  double maximumOutOfPlane = 0.2; ///< fraction of scatterers replaced
};

/** One labelled pair (batch of one) for `seed`; deterministic. */
TrainingSample SimulatePair(const SimulatedPairOptions & options, std::uint64_t seed);

/** Batches of simulated pairs with seeds drawn at or above FirstTrainingSeed. */
SampleSource MakeSimulatedPairSource(const SimulatedPairOptions & options);

/** `count` labelled pairs with seeds firstSeed, firstSeed + 1, ... (below FirstTrainingSeed: never trained on). */
std::vector<TrainingSample> MakeSimulatedValidationSet(const SimulatedPairOptions & options, int count,
                                                       std::uint64_t firstSeed = 1);

/** Pairs of frames of recorded sequences (see the tensor overload in uraftSampleSources.h). */
SampleSource MakeSequencePairSource(const std::vector<ImageSequence> & sequences, const SequencePairOptions & options);

/** Simulated free breathing (SimulateRespiratoryUltrasound), every frame paired with the first one. */
struct BreathingPairOptions
{
  int64_t size = 256;     ///< square frames, a multiple of 8
  double spacing = 0.2;   ///< mm
  unsigned frames = 40;
  double frameRate = 8.0; ///< frames per second
  double outOfPlane = 0.1;
};

/** The frames - 1 labelled pairs (batches of one) of one simulated sequence: lung for an even seed, liver for an odd
 *  one; the fixed image is the first frame. Deterministic. */
std::vector<TrainingSample> SimulateBreathingPairs(const BreathingPairOptions & options, std::uint64_t seed);

/** Recorded frames made into pairs as URAFTBenchmark makes them (MakeKnownMotionPair), one a batch. */
struct KnownMotionPairOptions
{
  int64_t size = 256;        ///< square pairs, a multiple of 8
  KnownMotionOptions motion; ///< in pixels of the pairs
};

/** Each draw: a random frame of a random sequence, the square about the sequence's imaged area shrunk to `size`
 *  pixels (the whole area seen, as at inference), warped by a new known field. Throws std::invalid_argument without
 *  frames. */
SampleSource MakeKnownMotionPairSource(const std::vector<ImageSequence> & sequences,
                                       const KnownMotionPairOptions & options);

/** Labelled pairs, one a batch, as MakeLabelledPairSource draws them. */
struct LabelledPairOptions
{
  int64_t size = 192;             ///< square pairs, a multiple of 8
  double simulatedShare = 0.5;    ///< the rest are recorded frames (all simulated when there is no sequence)
  WarpedPairOptions warped;       ///< how the recorded frames are warped
};

/** Labelled pairs: simulated pairs for `simulatedShare` of them, and crops of the sequences' frames warped by random
 *  smooth flows (WarpedPairs) for the rest. The crops may hold as little as a quarter of content, so that echo-free
 *  water and shadows are in them. */
SampleSource MakeLabelledPairSource(const std::vector<ImageSequence> & sequences, const LabelledPairOptions & options);

} // namespace uraft

#endif

#ifndef uraftDistillationPairs_h
#define uraftDistillationPairs_h

#include "uraftImageTypes.h"
#include "uraftTrainingSample.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace uraft
{

/** A registration that a network learns from: the field (fixed grid, mm) with fixed(x) ~ moving(x + u(x)). */
using TeacherRegistration =
  std::function<DisplacementFieldType::Pointer(const ImageType * fixed, const ImageType * moving)>;

struct DistillationPairOptions
{
  int64_t size = 128; ///< square crop, a multiple of 8
  int count = 512;    ///< pairs
  int maximumFrameGap = 3;
  /** The teacher registers whole frames resized (area averaging) so that their longer side is drawn in
   *  [minimumSide, maximumSide] pixels, never enlarged: the scales of URAFTTrain's recorded crops and of the
   *  benchmark's recordings. */
  double minimumSide = 256.0;
  double maximumSide = 512.0;
  double minimumContent = 0.8; ///< share of crop pixels brighter than the background, as SequencePairOptions'
  std::uint64_t seed = 1;
};

/** SMURF's self-supervision (Stone et al. 2021): pairs of frames of recorded sequences (random gaps in both
 *  directions, random scales), each registered whole by `teacher`, then cropped where the image has content; the
 *  teacher's field over the crop, in pixels, is the pair's teacherFlow. The teacher sees the whole frames, so its
 *  field also holds at the crop's borders, where the student sees only one side of the motion. Deterministic for a
 *  seed and teacher; `onPair(done)` runs after every pair. Throws std::invalid_argument when no sequence has two
 *  frames that reach options.size at the smallest scale. */
TrainingSample MakeDistillationPairs(const std::vector<ImageSequence> & sequences, const TeacherRegistration & teacher,
                                     const DistillationPairOptions & options,
                                     const std::function<void(int)> & onPair = {});

} // namespace uraft

#endif

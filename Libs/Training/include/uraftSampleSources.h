#ifndef uraftSampleSources_h
#define uraftSampleSources_h

#include "uraftTrainingSample.h"

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace uraft
{

/** Unlabelled pairs of frames from recorded sequences: random frame gaps in both directions, random crops
 *  (optionally of a downsampled frame) that lie mostly inside the imaged area. */
struct SequencePairOptions
{
  int64_t size = 128;
  int batchSize = 4;
  int maximumFrameGap = 3;
  double maximumDownsampling = 2.0; ///< crops cover size x f pixels of the frame, f in [1, this], then resized
  double minimumContent = 0.8;      ///< share of crop pixels brighter than the background
};

/** Pairs from sequences held as (T, H, W) tensors of raw intensities (any real or integer type); sequences with
 *  fewer than two frames, or frames smaller than options.size, are left out. Throws std::invalid_argument if none
 *  is left. */
SampleSource MakeSequencePairSource(std::vector<torch::Tensor> frameStacks, const SequencePairOptions & options);

/** Batches of `batchSize` pairs drawn with replacement from a fixed pool (N, 1, H, W); the pool's true flows, if
 *  any, go with them. */
SampleSource MakePoolSource(TrainingSample pool, int batchSize);

/** Each batch comes from one source, chosen with the given weights. */
SampleSource MixSources(std::vector<std::pair<SampleSource, double>> weightedSources);

} // namespace uraft

#endif

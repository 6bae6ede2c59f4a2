#ifndef uraftRefinementImages_h
#define uraftRefinementImages_h

// What the OpenCV-based refinements of a network's flow share (private to this library).

#include "uraftImageTypes.h"

#include <opencv2/core.hpp>
#include <torch/torch.h>

namespace uraft
{

/** The image's pixels, optionally smoothed (Gaussian of `smoothingSigma` pixels, 0 for none), mapped to 8 bits by
 *  its own 1st and 99th percentiles (NormalizeIntensity's [-1, 1], saturated beyond), so a gain change between two
 *  images does not bias an intensity term. */
cv::Mat ToNormalizedGray8(const ImageType * image, double smoothingSigma);

/** Throws std::invalid_argument unless `fixed`, `moving` and `flow` ((2, H, W)) share one size. */
void RequireOneSize(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow, const char * what);

/** Runs OpenCV's parallel loops, from now on and process-wide, on the OpenMP threads LibTorch computes on (as many
 *  as at::get_num_threads()) instead of OpenCV's own pool. On a few cores the two pools compete: LibTorch's idle
 *  threads keep spinning for a while after each operation, on the cores OpenCV's threads were given. */
void RunOpenCVOnLibTorchThreads();

/** A contiguous float copy of a (2, H, W) flow, on the CPU, that a refinement may write into. */
torch::Tensor WritableFlowCopy(const torch::Tensor & flow);

} // namespace uraft

#endif

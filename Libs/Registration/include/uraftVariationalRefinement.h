#ifndef uraftVariationalRefinement_h
#define uraftVariationalRefinement_h

#include "uraftImageTypes.h"

#include <torch/torch.h>

namespace uraft
{

/** Settings of the variational refinement. Lengths are in pixels of the fixed grid. */
struct VariationalRefinementParameters
{
  /** Outer (fixed-point) iterations of the minimisation; 0 turns the refinement off. */
  int fixedPointIterations = 5;
  /** Inner successive over-relaxation iterations per fixed-point iteration. */
  int sorIterations = 5;
  /** Weight of the flow's smoothness term (OpenCV's alpha). */
  float smoothnessWeight = 10.0F;
  /** Weight of the intensity constancy term (delta). */
  float intensityWeight = 5.0F;
  /** Weight of the gradient constancy term (gamma), which ignores gain changes between frames. */
  float gradientWeight = 10.0F;
  /** Gaussian pre-smoothing of both images against speckle; 0 turns it off. */
  double speckleSmoothingSigma = 0.7;
  /** Levels refined coarse to fine, each half the size of the next (1: full resolution only); none is made
   *  smaller than 16 pixels a side. */
  int pyramidLevels = 3;
};

/** Refines a flow at the images' full resolution by variational optical flow (cv::VariationalRefinement:
 *  intensity and gradient constancy with a smoothness term, Brox et al. 2004), coarse to fine over
 *  `pyramidLevels` levels, each adding the correction it finds to the flow: the network estimates its flow at
 *  1/8 resolution and upsamples it; this recovers the sub-pixel detail a full-resolution data term sees.
 *
 *  `flow` is in pixels of `fixed`'s grid, (2, H, W), x then y, with fixed(x) ~ moving(x + flow(x)) (the network's
 *  output); `moving` must lie on the same grid (resample it first). Each image's intensities are mapped to 8 bits
 *  by its own 1st and 99th percentiles, so a gain change between the two does not bias the intensity term.
 *  Returns a new flow. */
torch::Tensor RefineFlow(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow,
                         const VariationalRefinementParameters & parameters);

} // namespace uraft

#endif

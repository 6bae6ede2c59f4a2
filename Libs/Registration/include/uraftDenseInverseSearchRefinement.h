#ifndef uraftDenseInverseSearchRefinement_h
#define uraftDenseInverseSearchRefinement_h

#include "uraftImageTypes.h"

#include <torch/torch.h>

#include <string>

namespace uraft
{

/** Settings of the refinement by dense inverse search. */
struct DenseInverseSearchParameters
{
  /** OpenCV's preset (cv::DISOpticalFlow::PRESET_*): 0 ultrafast, 1 fast, 2 medium. */
  int preset = 2;
  /** Finest pyramid level of the patch search: 0 is full resolution, 1 half; -1 keeps the preset's (1 for
   *  medium, 2 for the others). */
  int finestScale = -1;
  /** Gradient-descent iterations of each patch's search at each level; 0 keeps the preset's (25 for medium, 16
   *  for fast, 12 for ultrafast). From the network's field 8 are more accurate than medium's 25, whose longer
   *  searches wander further from a good start, and cost no more (Docs/Results.md). */
  int gradientDescentIterations = 8;
};

/** "ultrafast", "fast" or "medium" as DenseInverseSearchParameters::preset; throws std::invalid_argument otherwise. */
int ParseDenseInverseSearchPreset(const std::string & name);
/** The preset's name, or its number when it has none. */
std::string DenseInverseSearchPresetName(int preset);

/** Refines a flow by dense inverse search (cv::DISOpticalFlow, Kroeger et al. 2016): coarse to fine, patches of
 *  8 pixels are matched by inverse-compositional gradient descent, densified, and refined variationally. The flow
 *  passed in is tried at every level as each patch's candidate beside the coarser level's estimate and its
 *  neighbours' (OpenCV's temporal candidates), and the candidate that matches best starts the patch's search:
 *  the network's estimate is kept where it matches and corrected where the patches find better.
 *
 *  `flow` is in pixels of `fixed`'s grid, (2, H, W), x then y, with fixed(x) ~ moving(x + flow(x)) (the network's
 *  output); `moving` must lie on the same grid. Both images are mapped to 8 bits by their own 1st and 99th
 *  percentiles, so a gain change between them does not bias the patch distances. Returns a new flow. */
torch::Tensor RefineFlow(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow,
                         const DenseInverseSearchParameters & parameters);

} // namespace uraft

#endif

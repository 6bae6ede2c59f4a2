#ifndef uraftFieldRefinement_h
#define uraftFieldRefinement_h

#include "uraftDenseInverseSearchRefinement.h"

#include <iosfwd>
#include <string>

namespace uraft
{

/** How the network's field, which it estimates at 1/8 resolution, is refined at full resolution.
 *  DenseInverseSearch matches patches coarse to fine from the network's field (uraftDenseInverseSearchRefinement.h);
 *  None keeps the network's field; Automatic (the default) is None where the model's fine update (FineUpdateBlock)
 *  runs, which is more accurate than the search on images of 128 pixels and more, and DenseInverseSearch elsewhere
 *  (URAFTSettings::Refines). Measured in Docs/Results.md. */
enum class FieldRefinement
{
  None,
  DenseInverseSearch,
  Automatic
};

/** "none", "dis" or "auto"; throws std::invalid_argument otherwise. */
FieldRefinement ParseFieldRefinement(const std::string & name);
std::string ToString(FieldRefinement refinement);
std::ostream & operator<<(std::ostream & os, FieldRefinement refinement);

/** The refinement and the settings of each kind. */
struct FieldRefinementParameters
{
  FieldRefinement method = FieldRefinement::Automatic;
  DenseInverseSearchParameters denseInverseSearch;
};

/** The parameters that the command lines' --fieldRefinement and --disPreset name, other settings at their
 *  defaults; throws std::invalid_argument for an unknown name. */
FieldRefinementParameters ParseFieldRefinementParameters(const std::string & method, const std::string & disPreset);

/** The refinement `parameters.method` of a flow in pixels of `fixed`'s grid ((2, H, W), x then y, the network's
 *  output); `moving` must lie on the same grid. None returns a copy; Automatic refines as DenseInverseSearch (it
 *  is the registration that gives way to a model's fine update). The first refinement moves OpenCV's parallel
 *  loops, process-wide, onto the OpenMP threads LibTorch computes on (cv::parallel::setParallelForBackend), so
 *  that the two libraries' thread pools do not compete for the cores. */
torch::Tensor RefineFlow(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow,
                         const FieldRefinementParameters & parameters);

/** The same for a field in mm on `fixed`'s grid; returns a new field on that grid. */
DisplacementFieldType::Pointer RefineDisplacementField(const ImageType * fixed, const ImageType * moving,
                                                       const DisplacementFieldType * field,
                                                       const FieldRefinementParameters & parameters);

/** One line describing the refinement and its settings, for PrintSelf and reports. */
std::string Describe(const FieldRefinementParameters & parameters);

} // namespace uraft

#endif

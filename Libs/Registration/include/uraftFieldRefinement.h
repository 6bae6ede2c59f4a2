#ifndef uraftFieldRefinement_h
#define uraftFieldRefinement_h

#include "uraftDenseInverseSearchRefinement.h"
#include "uraftVariationalRefinement.h"

#include <iosfwd>
#include <string>

namespace uraft
{

/** How the network's field, which it estimates at 1/8 resolution, is refined at full resolution.
 *  DenseInverseSearch (the default) matches patches coarse to fine from the network's field
 *  (uraftDenseInverseSearchRefinement.h); Variational minimises an intensity, gradient and smoothness energy
 *  linearised around it (uraftVariationalRefinement.h); None keeps the network's field. Measured in
 *  Docs/Results.md. */
enum class FieldRefinement
{
  None,
  DenseInverseSearch,
  Variational
};

/** "none", "dis" or "variational"; throws std::invalid_argument otherwise. */
FieldRefinement ParseFieldRefinement(const std::string & name);
std::string ToString(FieldRefinement refinement);
std::ostream & operator<<(std::ostream & os, FieldRefinement refinement);

/** The refinement and the settings of each kind. */
struct FieldRefinementParameters
{
  FieldRefinement method = FieldRefinement::DenseInverseSearch;
  DenseInverseSearchParameters denseInverseSearch;
  VariationalRefinementParameters variational;
};

/** The parameters that the command lines' --fieldRefinement and --disPreset name, other settings at their
 *  defaults; throws std::invalid_argument for an unknown name. */
FieldRefinementParameters ParseFieldRefinementParameters(const std::string & method, const std::string & disPreset);

/** The refinement `parameters.method` of a flow in pixels of `fixed`'s grid ((2, H, W), x then y, the network's
 *  output); `moving` must lie on the same grid. None returns a copy. The first refinement moves OpenCV's parallel
 *  loops, process-wide, onto the OpenMP threads LibTorch computes on (cv::parallel::setParallelForBackend), so
 *  that the two libraries' thread pools do not compete for the cores. */
torch::Tensor RefineFlow(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow,
                         const FieldRefinementParameters & parameters);

/** The same for a field in mm on `fixed`'s grid; returns a new field on that grid. */
DisplacementFieldType::Pointer RefineDisplacementField(const ImageType * fixed, const ImageType * moving,
                                                       const DisplacementFieldType * field,
                                                       const FieldRefinementParameters & parameters);

/** The fraction of the images' resolution at which the network runs (FlowEstimator::SetNetworkScale) when none is
 *  chosen: one half when a refinement at full resolution follows, which restores the detail (the benchmark's EPE
 *  within 3 % of the network's at full resolution in about half the time per frame, Docs/Results.md); full
 *  resolution for the network alone. */
double DefaultNetworkScale(const FieldRefinementParameters & parameters);

/** The scale the network runs at when `requested` is asked for: `requested` itself, or DefaultNetworkScale when it
 *  is 0 (the filter's, the pipeline's and the benchmark's "automatic"). */
double EffectiveNetworkScale(double requested, const FieldRefinementParameters & parameters);

/** Residual passes of the network (FlowEstimator::SetResidualPasses) when none are chosen: two for the network alone
 *  (benchmark EPE 1.13 against 1.44 px without them, Docs/Results.md), none when a refinement at full resolution
 *  follows, which recovers the same detail at a fraction of the cost. */
int DefaultResidualPasses(const FieldRefinementParameters & parameters);

/** The residual passes that ask for DefaultResidualPasses (the filter's, the pipeline's and the benchmark's
 *  "automatic"). */
constexpr int AutomaticResidualPasses = -1;

/** `requested` residual passes, or DefaultResidualPasses when it is AutomaticResidualPasses. */
int EffectiveResidualPasses(int requested, const FieldRefinementParameters & parameters);

/** One line describing the refinement and its settings, for PrintSelf and reports. */
std::string Describe(const FieldRefinementParameters & parameters);

} // namespace uraft

#endif

#ifndef uraftFieldRefiner_h
#define uraftFieldRefiner_h

#include "uraftFieldRefinement.h"

#include <memory>
#include <string>

namespace uraft
{

/** A full-resolution refinement of the network's field, set on itk::URAFTImageRegistrationFilter as an object
 *  (SetFieldRefiner). Refine takes and returns a flow in pixels of `fixed`'s grid ((2, H, W), x then y), with
 *  `moving` on the same grid. Implement it to plug another refinement into the filter. */
class FieldRefiner
{
public:
  virtual ~FieldRefiner() = default;
  virtual torch::Tensor Refine(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow) const = 0;
  /** One line naming the refinement and its settings, for PrintSelf and reports. */
  virtual std::string Describe() const = 0;
  /** Whether the filter skips this refinement where the model runs its fine update instead (an automatic
   *  refinement, URAFTSettings::Refines). */
  virtual bool GivesWayToFineUpdate() const { return false; }
};

/** The refiner of these parameters (dense inverse search, giving way to a fine update where Automatic); null for
 *  FieldRefinement::None. */
std::shared_ptr<const FieldRefiner> CreateFieldRefiner(const FieldRefinementParameters & parameters);

} // namespace uraft

#endif

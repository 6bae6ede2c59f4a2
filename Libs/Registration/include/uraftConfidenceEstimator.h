#ifndef uraftConfidenceEstimator_h
#define uraftConfidenceEstimator_h

#include "uraftConfidenceNetwork.h"
#include "uraftImageTypes.h"
#include "uraftRegistrationMethod.h"

#include <filesystem>

namespace uraft
{

/** How the per-pixel confidence of a registration's field is estimated from the fixed image, the moving image on
 *  its grid and the forward and backward flows: by a learned confidence network (exp(-b) of the error b it expects
 *  from their ConfidenceEvidence), or by the forward-backward agreement times texture (FieldConfidence) where it
 *  holds none. Copies share the network, which
 *  estimation does not change, so that threads registering frames at once can use one estimator. */
class ConfidenceEstimator
{
public:
  /** The forward-backward agreement times texture. */
  ConfidenceEstimator() = default;
  explicit ConfidenceEstimator(ConfidenceNetwork network);

  /** The learned confidence of a confidence model file, or of the shipped one (uraft-confidence.pt beside the
   *  shipped models) where `path` is empty; throws std::runtime_error as LoadConfidenceModel does. */
  static ConfidenceEstimator Learned(const std::filesystem::path & path = {});

  bool IsLearned() const { return !m_Network.is_empty(); }

  /** The confidence in [0, 1] on the fixed grid; flows (2, H, W) in pixels, the backward one of the swapped pair. */
  ImageType::Pointer Estimate(const ImageType * fixed, const ImageType * movingOnGrid, const torch::Tensor & forward,
                              const torch::Tensor & backward) const;

private:
  ConfidenceNetwork m_Network{ nullptr };
};

/** The confidence of `forward`, a field of `method` for (fixed, moving), by `estimator`, with the method's
 *  registration of the swapped pair on the fixed grid, started from zero: costs one registration. */
ImageType::Pointer RegistrationConfidence(RegistrationMethod & method, const ImageType * fixed, const ImageType * moving,
                                          const DisplacementFieldType * forward, const ConfidenceEstimator & estimator);

} // namespace uraft

#endif

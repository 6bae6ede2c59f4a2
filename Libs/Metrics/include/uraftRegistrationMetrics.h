#ifndef uraftRegistrationMetrics_h
#define uraftRegistrationMetrics_h

#include "uraftMetricRegion.h"

#include <cstddef>

namespace uraft
{

/** Statistics of a per-pixel magnitude (mm) over a MetricRegion. */
struct MagnitudeStatistics
{
  double mean = 0.0;
  double rms = 0.0;
  double maximum = 0.0;
  std::size_t pixels = 0; ///< number of pixels evaluated
};

/** End-point error: EPE = mean over the region's pixels x of ||u_est(x) - u_true(x)||, in mm.
 *  Both fields follow the project's convention (fixed grid, mm, fixed(x) ~ moving(x + u(x))) and must share
 *  one grid; otherwise std::invalid_argument. The identity (zero) estimate gives the mean true displacement,
 *  the reference an estimate must beat. */
MagnitudeStatistics EndPointError(const DisplacementFieldType * estimated, const DisplacementFieldType * truth,
                                  const MetricRegion & region = {});

/** Mean end-point error (the `mean` of EndPointError). */
double MeanEndPointError(const DisplacementFieldType * estimated, const DisplacementFieldType * truth,
                         const MetricRegion & region = {});

/** Residual motion after compensation: the moving image warped with u_est still differs from the fixed image
 *  by the motion u_true - u_est (to first order, neglecting the composition of the two fields), so
 *  residual = mean over the region of ||u_true(x) - u_est(x)||, in mm. By this definition it equals the mean
 *  EPE; it is reported under its own name for the respiratory-motion-compensation experiments. */
double ResidualMotion(const DisplacementFieldType * truth, const DisplacementFieldType * estimated,
                      const MetricRegion & region = {});

/** Statistics of ||u(x)|| (mm) over the region. */
MagnitudeStatistics DisplacementMagnitude(const DisplacementFieldType * field, const MetricRegion & region = {});

/** Mean ||u(x)|| (mm) over the region. */
double MeanDisplacementMagnitude(const DisplacementFieldType * field, const MetricRegion & region = {});

/** Determinant of the Jacobian of x -> x + u(x) in physical space, by itk::DisplacementFieldJacobianDeterminantFilter
 *  with UseImageSpacing on (central differences); a non-identity image direction is taken into account. */
ImageType::Pointer JacobianDeterminant(const DisplacementFieldType * field);

/** Percentage (0-100) of the region's pixels where the Jacobian determinant is <= 0 (folding). */
double FoldingPercentage(const DisplacementFieldType * field, const MetricRegion & region = {});

/** Mean of an image's values over the region (a confidence map's mean, say). */
double MeanValue(const ImageType * image, const MetricRegion & region = {});

} // namespace uraft

#endif

#ifndef uraftImageIO_h
#define uraftImageIO_h

#include "uraftImageTypes.h"

#include <filesystem>

namespace uraft
{

/** Reads a 2-D image of any ITK-readable format (.mha/.mhd/.nrrd/.nii/.nii.gz/.png/.jpg/DICOM) as float,
 *  keeping spacing, origin and direction. A 3-D file with one slice is accepted; a true volume, a missing,
 *  truncated or non-image file throws std::runtime_error with a one-line message. */
ImageType::Pointer ReadImage(const std::filesystem::path & path);

/** Writes atomically (see AtomicOutput). Pixel type follows the format: 8-bit for .png/.jpg (clamped),
 *  float otherwise. */
void WriteImage(const ImageType * image, const std::filesystem::path & path);

/** Reads a displacement field: a 2-component vector image (.mha/.nrrd/.nii.gz), a 3-component one with z = 0,
 *  or an ITK displacement-field transform file (.h5). */
DisplacementFieldType::Pointer ReadDisplacementField(const std::filesystem::path & path);

/** Writes a displacement field: `.h5`/`.hdf5` as an ITK DisplacementFieldTransform; other extensions as a
 *  2-component vector image in mm. */
void WriteDisplacementField(const DisplacementFieldType * field, const std::filesystem::path & path);

/** The moving image resampled onto the fixed image's grid (linear interpolation, zero outside). Returns the
 *  moving image itself when the grids already agree. */
ImageType::Pointer ResampleOntoGrid(const ImageType * moving, const ImageType * fixed);

/** The image itself when every pixel is finite, else a copy whose NaN and infinite pixels hold the smallest finite
 *  value (zero if there is none): the background, as the network's intensity normalisation treats them. Demons
 *  forces, warping and metrics would otherwise spread NaN over their results. */
ImageType::Pointer WithFinitePixels(const ImageType * image);

/** True if both images share size, spacing, origin and direction (to a small tolerance). */
bool SameGrid(const itk::ImageBase<ImageDimension> * a, const itk::ImageBase<ImageDimension> * b);

} // namespace uraft

#endif

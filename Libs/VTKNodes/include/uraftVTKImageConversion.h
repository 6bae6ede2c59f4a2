#ifndef uraftVTKImageConversion_h
#define uraftVTKImageConversion_h

#include "uraftImageTypes.h"

#include <vtkImageData.h>
#include <vtkSmartPointer.h>

namespace uraft
{

/** Conversions between the project's ITK images and vtkImageData by buffer copy. Geometry is kept exactly:
 *  extent from the ITK region's index and size, spacing, origin and the direction matrix (VTK 9.1's
 *  vtkImageData::SetDirectionMatrix); a 2-D image is the z = 0 slice of a 1-slice volume with z spacing 1 and the
 *  2 x 2 direction embedded in the upper-left block. A 2D+t sequence (a 3-D image) maps to a volume whose slices
 *  along z are the frames. Pixels are float; vectors (mm, physical space, as in ITK) are float tuples named
 *  "Displacement", the point data's active scalars (with 3 components also its active vectors: VTK's vector
 *  attribute needs 3); scalar images are named "ImageScalars". */

vtkSmartPointer<vtkImageData> ToVTKImage(const ImageType * image);
vtkSmartPointer<vtkImageData> ToVTKImage(const SequenceImageType * image);
/** `components` is 2 (x, y) or 3 (x, y, 0: what vtkGridTransform and glyph filters expect). */
vtkSmartPointer<vtkImageData> ToVTKImage(const DisplacementFieldType * field, int components = 2);
vtkSmartPointer<vtkImageData> ToVTKImage(const DisplacementFieldSequenceImageType * fields, int components = 2);

/** A field sequence as one volume: slice k is field k; z spacing is the mean interval between the time stamps (1
 *  without them), and the time stamps are kept in the field data array "Timestamps". */
vtkSmartPointer<vtkImageData> ToVTKImage(const DisplacementFieldSequence & fields, int components = 2);

/** Adds a field's confidence (uraft::ForwardBackwardConfidence) as the point-data array "Confidence" of a
 *  converted image or field of the same grid, so that a viewer can colour it by confidence; the active scalars
 *  stay. Throws std::invalid_argument when the point counts differ. */
void AddConfidenceArray(vtkImageData * image, const ImageType * confidence);

/** From a 1-slice, 1-component vtkImageData (any numeric type, cast to float). Throws std::invalid_argument for
 *  a volume, several components, no scalars, or a direction that does not keep the image in its plane. */
ImageType::Pointer ToITKImage(vtkImageData * image);
/** From a volume of one component per voxel: the z slices are the frames. */
SequenceImageType::Pointer ToITKSequenceImage(vtkImageData * image);
/** From a 1-slice image of 2 or 3 components (the third, out of plane, is dropped): the active vectors, else the
 *  active scalars, else the first point-data array. */
DisplacementFieldType::Pointer ToITKDisplacementField(vtkImageData * image);
/** From a volume of 2- or 3-component vectors, one slice per frame; time stamps from the "Timestamps" field data
 *  when it has one value per slice, else z origin + k z spacing. */
DisplacementFieldSequence ToITKDisplacementFieldSequence(vtkImageData * image);

} // namespace uraft

#endif

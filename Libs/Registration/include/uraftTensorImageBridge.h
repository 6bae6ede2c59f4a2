#ifndef uraftTensorImageBridge_h
#define uraftTensorImageBridge_h

#include "uraftImageTypes.h"

#include <torch/torch.h>

namespace uraft
{

/** Pixels of a 2-D image as an (H, W) float tensor; row r holds index[1] = r. */
torch::Tensor ImageToTensor(const ImageType * image);

/** An image on `grid`'s geometry with the values of an (H, W) tensor. */
ImageType::Pointer TensorToImage(const torch::Tensor & pixels, const itk::ImageBase<ImageDimension> * grid);

/** Physical displacement field (mm) to the network's flow: (2, H, W) in pixel index units, x then y,
 *  p = (D S)^-1 u for direction D and spacing S. */
torch::Tensor DisplacementFieldToFlow(const DisplacementFieldType * field);

/** The network's flow (2, H, W, pixel units) as a physical displacement field u = D S p on `grid`. */
DisplacementFieldType::Pointer FlowToDisplacementField(const torch::Tensor & flow,
                                                       const itk::ImageBase<ImageDimension> * grid);

} // namespace uraft

#endif

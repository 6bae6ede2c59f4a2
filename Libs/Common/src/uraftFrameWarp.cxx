#include "uraftFrameWarp.h"

#include "itkLinearInterpolateImageFunction.h"
#include "itkWarpImageFilter.h"

namespace uraft
{

ImageType::Pointer
WarpFrame(const ImageType * frame, const DisplacementFieldType * field, unsigned workUnits)
{
  auto warp = itk::WarpImageFilter<ImageType, ImageType, DisplacementFieldType>::New();
  if (workUnits > 0)
  {
    warp->SetNumberOfWorkUnits(workUnits);
  }
  warp->SetInput(frame);
  warp->SetDisplacementField(field);
  warp->SetOutputParametersFromImage(field);
  warp->SetInterpolator(itk::LinearInterpolateImageFunction<ImageType, double>::New());
  warp->SetEdgePaddingValue(0.0f);
  warp->Update();
  ImageType::Pointer output = warp->GetOutput();
  output->DisconnectPipeline();
  return output;
}

} // namespace uraft

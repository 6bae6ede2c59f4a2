// reader -> itk::URAFTImageRegistrationFilter -> itk::WarpImageFilter -> writer: frame 1 of a 2D+t sequence
// registered to frame 0, the warped frame written. Usage: RegisterFrames sequence.mha warped.mha
#include "itkExtractImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkURAFTImageRegistrationFilter.h"
#include "itkWarpImageFilter.h"

#include <iostream>

int main(int argc, char * argv[])
{
  if (argc != 3)
  {
    std::cerr << "usage: RegisterFrames sequence.mha warped.mha\n";
    return 2;
  }
  using Image = itk::Image<float, 2>;
  using Field = itk::Image<itk::Vector<float, 2>, 2>;
  try
  {
    auto reader = itk::ImageFileReader<itk::Image<float, 3>>::New();
    reader->SetFileName(argv[1]);
    reader->Update();
    auto frame = [&](itk::IndexValueType index) {
      auto region = reader->GetOutput()->GetLargestPossibleRegion();
      region.SetIndex(2, index);
      region.SetSize(2, 0);
      auto extract = itk::ExtractImageFilter<itk::Image<float, 3>, Image>::New();
      extract->SetInput(reader->GetOutput());
      extract->SetExtractionRegion(region);
      extract->SetDirectionCollapseToSubmatrix();
      extract->Update();
      return Image::Pointer(extract->GetOutput());
    };
    const auto fixed = frame(0);
    const auto moving = frame(1);

    auto registration = itk::URAFTImageRegistrationFilter<Image, Image, Field>::New();
    registration->SetFixedImage(fixed);
    registration->SetMovingImage(moving);
    auto warp = itk::WarpImageFilter<Image, Image, Field>::New();
    warp->SetInput(moving);
    warp->SetDisplacementField(registration->GetOutput());
    warp->SetOutputParametersFromImage(fixed);
    itk::WriteImage(warp->GetOutput(), argv[2]);
  }
  catch (const std::exception & error)
  {
    std::cerr << "RegisterFrames: " << error.what() << '\n';
    return 1;
  }
  return 0;
}

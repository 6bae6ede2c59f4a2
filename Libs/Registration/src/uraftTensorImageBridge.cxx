#include "uraftTensorImageBridge.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

namespace uraft
{
namespace
{

itk::Matrix<double, 2, 2>
IndexToPhysical(const itk::ImageBase<ImageDimension> * grid)
{
  itk::Matrix<double, 2, 2> matrix = grid->GetDirection();
  for (unsigned row = 0; row < 2; ++row)
  {
    for (unsigned column = 0; column < 2; ++column)
    {
      matrix(row, column) *= grid->GetSpacing()[column];
    }
  }
  return matrix;
}

template <typename TImage>
typename TImage::Pointer
AllocateOn(const itk::ImageBase<ImageDimension> * grid)
{
  auto image = TImage::New();
  image->SetRegions(grid->GetLargestPossibleRegion());
  image->SetSpacing(grid->GetSpacing());
  image->SetOrigin(grid->GetOrigin());
  image->SetDirection(grid->GetDirection());
  image->Allocate();
  return image;
}

} // namespace

torch::Tensor
ImageToTensor(const ImageType * image)
{
  const auto region = image->GetBufferedRegion();
  auto tensor = torch::empty({ static_cast<int64_t>(region.GetSize(1)), static_cast<int64_t>(region.GetSize(0)) });
  auto * out = tensor.data_ptr<float>();
  for (itk::ImageRegionConstIterator<ImageType> it(image, region); !it.IsAtEnd(); ++it)
  {
    *out++ = it.Get();
  }
  return tensor;
}

ImageType::Pointer
TensorToImage(const torch::Tensor & pixels, const itk::ImageBase<ImageDimension> * grid)
{
  auto image = AllocateOn<ImageType>(grid);
  const auto size = image->GetLargestPossibleRegion().GetSize();
  TORCH_CHECK(pixels.dim() == 2 && pixels.size(0) == static_cast<int64_t>(size[1]) &&
                pixels.size(1) == static_cast<int64_t>(size[0]),
              "tensor and grid sizes differ");
  auto values = pixels.to(torch::kFloat).contiguous();
  std::copy_n(values.data_ptr<float>(), values.numel(), image->GetBufferPointer());
  return image;
}

torch::Tensor
DisplacementFieldToFlow(const DisplacementFieldType * field)
{
  const auto toIndex = IndexToPhysical(field).GetInverse();
  const auto region = field->GetBufferedRegion();
  const int64_t height = region.GetSize(1);
  const int64_t width = region.GetSize(0);
  auto flow = torch::empty({ 2, height, width });
  auto * x = flow.data_ptr<float>();
  auto * y = x + height * width;
  for (itk::ImageRegionConstIterator<DisplacementFieldType> it(field, region); !it.IsAtEnd(); ++it)
  {
    const auto & u = it.Get();
    *x++ = static_cast<float>(toIndex[0][0] * u[0] + toIndex[0][1] * u[1]);
    *y++ = static_cast<float>(toIndex[1][0] * u[0] + toIndex[1][1] * u[1]);
  }
  return flow;
}

DisplacementFieldType::Pointer
FlowToDisplacementField(const torch::Tensor & flow, const itk::ImageBase<ImageDimension> * grid)
{
  auto field = AllocateOn<DisplacementFieldType>(grid);
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  TORCH_CHECK(flow.dim() == 3 && flow.size(0) == 2 && flow.size(1) == static_cast<int64_t>(size[1]) &&
                flow.size(2) == static_cast<int64_t>(size[0]),
              "flow and grid sizes differ");
  const auto toPhysical = IndexToPhysical(grid);
  auto values = flow.to(torch::kFloat).contiguous();
  const auto * x = values.data_ptr<float>();
  const auto * y = x + values.size(1) * values.size(2);
  for (itk::ImageRegionIterator<DisplacementFieldType> it(field, field->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it, ++x, ++y)
  {
    VectorType u;
    u[0] = static_cast<float>(toPhysical[0][0] * *x + toPhysical[0][1] * *y);
    u[1] = static_cast<float>(toPhysical[1][0] * *x + toPhysical[1][1] * *y);
    it.Set(u);
  }
  return field;
}

} // namespace uraft

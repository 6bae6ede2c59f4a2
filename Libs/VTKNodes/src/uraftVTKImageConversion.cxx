#include "uraftVTKImageConversion.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

namespace uraft
{
namespace
{

template <unsigned int D>
void CopyGeometry(const itk::ImageBase<D> * in, vtkImageData * out)
{
  const auto region = in->GetBufferedRegion();
  int extent[6] = { 0, 0, 0, 0, 0, 0 };
  double spacing[3] = { 1.0, 1.0, 1.0 };
  double origin[3] = { 0.0, 0.0, 0.0 };
  double direction[9] = { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
  for (unsigned int d = 0; d < D; ++d)
  {
    extent[2 * d] = static_cast<int>(region.GetIndex(d));
    extent[2 * d + 1] = static_cast<int>(region.GetIndex(d) + static_cast<itk::IndexValueType>(region.GetSize(d))) - 1;
    spacing[d] = in->GetSpacing()[d];
    origin[d] = in->GetOrigin()[d];
    for (unsigned int e = 0; e < D; ++e)
    {
      direction[3 * d + e] = in->GetDirection()[d][e];
    }
  }
  out->SetExtent(extent);
  out->SetSpacing(spacing);
  out->SetOrigin(origin);
  out->SetDirectionMatrix(direction);
}

/** Reads the geometry of `in` into an ITK image of dimension D; for D = 2 checks that the image is one slice in
 *  its plane. */
template <typename TImage>
typename TImage::Pointer AllocateFrom(vtkImageData * in)
{
  constexpr unsigned int D = TImage::ImageDimension;
  if (!in)
  {
    throw std::invalid_argument("no VTK image to convert");
  }
  int extent[6];
  in->GetExtent(extent);
  const double * spacing = in->GetSpacing();
  const double * origin = in->GetOrigin();
  vtkMatrix3x3 * matrix = in->GetDirectionMatrix();
  if (D == 2)
  {
    if (extent[5] != extent[4])
    {
      throw std::invalid_argument("the VTK image is a volume of " + std::to_string(extent[5] - extent[4] + 1) +
                                  " slices, not a 2-D image");
    }
    const bool inPlane = std::abs(matrix->GetElement(0, 2)) < 1e-6 && std::abs(matrix->GetElement(1, 2)) < 1e-6 &&
                         std::abs(matrix->GetElement(2, 0)) < 1e-6 && std::abs(matrix->GetElement(2, 1)) < 1e-6 &&
                         std::abs(matrix->GetElement(2, 2) - 1.0) < 1e-6;
    if (!inPlane)
    {
      throw std::invalid_argument("the VTK image's direction tilts it out of its plane; it is not a 2-D image");
    }
  }
  typename TImage::RegionType region;
  typename TImage::SpacingType itkSpacing;
  typename TImage::PointType itkOrigin;
  typename TImage::DirectionType direction;
  for (unsigned int d = 0; d < D; ++d)
  {
    if (extent[2 * d + 1] < extent[2 * d])
    {
      throw std::invalid_argument("the VTK image is empty");
    }
    region.SetIndex(d, extent[2 * d]);
    region.SetSize(d, static_cast<itk::SizeValueType>(extent[2 * d + 1] - extent[2 * d] + 1));
    itkSpacing[d] = spacing[d];
    itkOrigin[d] = origin[d];
    for (unsigned int e = 0; e < D; ++e)
    {
      direction[d][e] = matrix->GetElement(static_cast<int>(d), static_cast<int>(e));
    }
  }
  auto image = TImage::New();
  image->SetRegions(region);
  image->SetSpacing(itkSpacing);
  image->SetOrigin(itkOrigin);
  image->SetDirection(direction);
  image->Allocate();
  return image;
}

vtkDataArray * ScalarArray(vtkImageData * in)
{
  vtkDataArray * array = in ? in->GetPointData()->GetScalars() : nullptr;
  if (!array && in && in->GetPointData()->GetNumberOfArrays() > 0)
  {
    array = in->GetPointData()->GetArray(0);
  }
  if (!array)
  {
    throw std::invalid_argument("the VTK image has no point data to convert");
  }
  if (array->GetNumberOfComponents() != 1)
  {
    throw std::invalid_argument("the VTK image has " + std::to_string(array->GetNumberOfComponents()) +
                                " components per pixel; a scalar image needs 1");
  }
  return array;
}

vtkDataArray * VectorArray(vtkImageData * in)
{
  vtkDataArray * array = in ? in->GetPointData()->GetVectors() : nullptr;
  if (!array && in)
  {
    array = in->GetPointData()->GetScalars();
  }
  if (!array && in && in->GetPointData()->GetNumberOfArrays() > 0)
  {
    array = in->GetPointData()->GetArray(0);
  }
  if (!array)
  {
    throw std::invalid_argument("the VTK image has no point data to convert");
  }
  if (array->GetNumberOfComponents() != 2 && array->GetNumberOfComponents() != 3)
  {
    throw std::invalid_argument("a displacement field needs 2 or 3 components per pixel, the VTK image has " +
                                std::to_string(array->GetNumberOfComponents()));
  }
  return array;
}

template <typename TImage>
vtkSmartPointer<vtkImageData> ScalarsToVTK(const TImage * image)
{
  if (!image)
  {
    throw std::invalid_argument("no image to convert");
  }
  auto out = vtkSmartPointer<vtkImageData>::New();
  CopyGeometry(image, out);
  const auto count = static_cast<vtkIdType>(image->GetBufferedRegion().GetNumberOfPixels());
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName("ImageScalars");
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(count);
  std::memcpy(array->GetPointer(0), image->GetBufferPointer(), sizeof(float) * static_cast<std::size_t>(count));
  out->GetPointData()->SetScalars(array);
  return out;
}

template <typename TField>
vtkSmartPointer<vtkImageData> VectorsToVTK(const TField * field, int components)
{
  if (!field)
  {
    throw std::invalid_argument("no displacement field to convert");
  }
  if (components != 2 && components != 3)
  {
    throw std::invalid_argument("a displacement field converts to 2 or 3 components");
  }
  auto out = vtkSmartPointer<vtkImageData>::New();
  CopyGeometry(field, out);
  const auto count = static_cast<vtkIdType>(field->GetBufferedRegion().GetNumberOfPixels());
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName("Displacement");
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(count);
  const VectorType * in = field->GetBufferPointer();
  float * data = array->GetPointer(0);
  for (vtkIdType i = 0; i < count; ++i)
  {
    data[components * i] = in[i][0];
    data[components * i + 1] = in[i][1];
    if (components == 3)
    {
      data[components * i + 2] = 0.0f;
    }
  }
  out->GetPointData()->SetScalars(array);
  if (components == 3)
  {
    out->GetPointData()->SetVectors(array); // VTK's vector attribute has 3 components
  }
  return out;
}

template <typename TImage>
typename TImage::Pointer ScalarsToITK(vtkImageData * in)
{
  vtkDataArray * array = ScalarArray(in);
  auto image = AllocateFrom<TImage>(in);
  const auto count = static_cast<vtkIdType>(image->GetBufferedRegion().GetNumberOfPixels());
  if (array->GetNumberOfTuples() != count)
  {
    throw std::invalid_argument("the VTK image's point data does not match its extent");
  }
  float * out = image->GetBufferPointer();
  for (vtkIdType i = 0; i < count; ++i)
  {
    out[i] = static_cast<float>(array->GetComponent(i, 0));
  }
  return image;
}

template <typename TField>
typename TField::Pointer VectorsToITK(vtkImageData * in)
{
  vtkDataArray * array = VectorArray(in);
  auto field = AllocateFrom<TField>(in);
  const auto count = static_cast<vtkIdType>(field->GetBufferedRegion().GetNumberOfPixels());
  if (array->GetNumberOfTuples() != count)
  {
    throw std::invalid_argument("the VTK image's point data does not match its extent");
  }
  VectorType * out = field->GetBufferPointer();
  for (vtkIdType i = 0; i < count; ++i)
  {
    out[i][0] = static_cast<float>(array->GetComponent(i, 0));
    out[i][1] = static_cast<float>(array->GetComponent(i, 1));
  }
  return field;
}

} // namespace

vtkSmartPointer<vtkImageData> ToVTKImage(const ImageType * image)
{
  return ScalarsToVTK(image);
}

vtkSmartPointer<vtkImageData> ToVTKImage(const SequenceImageType * image)
{
  return ScalarsToVTK(image);
}

void AddConfidenceArray(vtkImageData * image, const ImageType * confidence)
{
  const auto count = static_cast<vtkIdType>(confidence->GetLargestPossibleRegion().GetNumberOfPixels());
  if (image->GetNumberOfPoints() != count)
  {
    throw std::invalid_argument("the confidence and the image have different numbers of pixels");
  }
  vtkNew<vtkFloatArray> array;
  array->SetName("Confidence");
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(count);
  std::copy(confidence->GetBufferPointer(), confidence->GetBufferPointer() + count, array->GetPointer(0));
  image->GetPointData()->AddArray(array);
}

vtkSmartPointer<vtkImageData> ToVTKImage(const DisplacementFieldType * field, int components)
{
  return VectorsToVTK(field, components);
}

vtkSmartPointer<vtkImageData> ToVTKImage(const DisplacementFieldSequenceImageType * fields, int components)
{
  return VectorsToVTK(fields, components);
}

vtkSmartPointer<vtkImageData> ToVTKImage(const DisplacementFieldSequence & fields, int components)
{
  if (fields.fields.empty() || !fields.fields.front())
  {
    throw std::invalid_argument("no displacement field to convert");
  }
  const DisplacementFieldType * first = fields.fields.front();
  const auto region = first->GetBufferedRegion();
  auto stacked = DisplacementFieldSequenceImageType::New();
  DisplacementFieldSequenceImageType::RegionType region3;
  DisplacementFieldSequenceImageType::SpacingType spacing;
  DisplacementFieldSequenceImageType::PointType origin;
  DisplacementFieldSequenceImageType::DirectionType direction;
  direction.SetIdentity();
  for (unsigned int d = 0; d < 2; ++d)
  {
    region3.SetIndex(d, region.GetIndex(d));
    region3.SetSize(d, region.GetSize(d));
    spacing[d] = first->GetSpacing()[d];
    origin[d] = first->GetOrigin()[d];
    for (unsigned int e = 0; e < 2; ++e)
    {
      direction[d][e] = first->GetDirection()[d][e];
    }
  }
  const std::size_t n = fields.fields.size();
  const bool timed = fields.timestamps.size() == n;
  region3.SetIndex(2, 0);
  region3.SetSize(2, n);
  spacing[2] = timed && n > 1 ? (fields.timestamps.back() - fields.timestamps.front()) / static_cast<double>(n - 1) : 1.0;
  if (!(spacing[2] > 0.0))
  {
    spacing[2] = 1.0;
  }
  origin[2] = timed ? fields.timestamps.front() : 0.0;
  stacked->SetRegions(region3);
  stacked->SetSpacing(spacing);
  stacked->SetOrigin(origin);
  stacked->SetDirection(direction);
  stacked->Allocate();
  const std::size_t pixels = region.GetNumberOfPixels();
  for (std::size_t k = 0; k < n; ++k)
  {
    const DisplacementFieldType * field = fields.fields[k];
    if (!field || field->GetBufferedRegion() != region)
    {
      throw std::invalid_argument("the displacement fields of a sequence must share one grid");
    }
    std::memcpy(stacked->GetBufferPointer() + k * pixels, field->GetBufferPointer(), sizeof(VectorType) * pixels);
  }
  vtkSmartPointer<vtkImageData> out = VectorsToVTK(stacked.GetPointer(), components);
  if (timed)
  {
    auto times = vtkSmartPointer<vtkDoubleArray>::New();
    times->SetName("Timestamps");
    times->SetNumberOfValues(static_cast<vtkIdType>(n));
    for (std::size_t k = 0; k < n; ++k)
    {
      times->SetValue(static_cast<vtkIdType>(k), fields.timestamps[k]);
    }
    out->GetFieldData()->AddArray(times);
  }
  return out;
}

ImageType::Pointer ToITKImage(vtkImageData * image)
{
  return ScalarsToITK<ImageType>(image);
}

SequenceImageType::Pointer ToITKSequenceImage(vtkImageData * image)
{
  return ScalarsToITK<SequenceImageType>(image);
}

DisplacementFieldType::Pointer ToITKDisplacementField(vtkImageData * image)
{
  return VectorsToITK<DisplacementFieldType>(image);
}

DisplacementFieldSequence ToITKDisplacementFieldSequence(vtkImageData * image)
{
  const auto volume = VectorsToITK<DisplacementFieldSequenceImageType>(image);
  const auto region = volume->GetBufferedRegion();
  const std::size_t n = region.GetSize(2);
  DisplacementFieldSequence sequence;
  DisplacementFieldType::RegionType region2;
  DisplacementFieldType::SpacingType spacing;
  DisplacementFieldType::PointType origin;
  DisplacementFieldType::DirectionType direction;
  for (unsigned int d = 0; d < 2; ++d)
  {
    region2.SetIndex(d, region.GetIndex(d));
    region2.SetSize(d, region.GetSize(d));
    spacing[d] = volume->GetSpacing()[d];
    origin[d] = volume->GetOrigin()[d];
    for (unsigned int e = 0; e < 2; ++e)
    {
      direction[d][e] = volume->GetDirection()[d][e];
    }
  }
  const std::size_t pixels = region2.GetNumberOfPixels();
  vtkDataArray * times = image->GetFieldData() ? image->GetFieldData()->GetArray("Timestamps") : nullptr;
  for (std::size_t k = 0; k < n; ++k)
  {
    auto field = DisplacementFieldType::New();
    field->SetRegions(region2);
    field->SetSpacing(spacing);
    field->SetOrigin(origin);
    field->SetDirection(direction);
    field->Allocate();
    std::memcpy(field->GetBufferPointer(), volume->GetBufferPointer() + k * pixels, sizeof(VectorType) * pixels);
    sequence.fields.push_back(field);
    const double t = times && static_cast<std::size_t>(times->GetNumberOfTuples()) == n
                       ? times->GetComponent(static_cast<vtkIdType>(k), 0)
                       : volume->GetOrigin()[2] +
                           static_cast<double>(region.GetIndex(2) + static_cast<itk::IndexValueType>(k)) *
                             volume->GetSpacing()[2];
    sequence.timestamps.push_back(t);
  }
  return sequence;
}

} // namespace uraft

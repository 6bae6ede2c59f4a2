#include "uraftImageIO.h"

#include "uraftAtomicOutput.h"
#include "uraftReaderConsole.h"

#include "itkCastImageFilter.h"
#include "itkCompositeTransform.h"
#include "itkDisplacementFieldTransform.h"
#include "itkExtractImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOBase.h"
#include "itkImageIOFactory.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkMetaImageIO.h"
#include "itkResampleImageFilter.h"
#include "itkTransformFileReader.h"
#include "itkTransformFileWriter.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace uraft
{
namespace
{

namespace fs = std::filesystem;

using TransformType = itk::DisplacementFieldTransform<float, ImageDimension>;

std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool HasSuffix(const fs::path & path, std::initializer_list<const char *> suffixes)
{
  const std::string name = Lower(path.filename().string());
  for (const char * suffix : suffixes)
  {
    const std::string s(suffix);
    if (name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
    {
      return true;
    }
  }
  return false;
}

bool IsEightBitFormat(const fs::path & path) { return HasSuffix(path, { ".png", ".jpg", ".jpeg" }); }
bool IsTransformFormat(const fs::path & path) { return HasSuffix(path, { ".h5", ".hdf5" }); }
/** `.slicer.nrrd`/`.slicer.mha`: a 3-D single-slice image of 3-D vectors (z = 0), which Slicer loads as a grid
 *  transform. */
bool IsSlicerFieldFormat(const fs::path & path) { return HasSuffix(path, { ".slicer.nrrd", ".slicer.mha" }); }

/** The text of an exception on one line, without ITK's "ITK ERROR: Class(0x...): " prefix. */
std::string OneLine(const std::exception & e)
{
  std::string text;
  if (const auto * itkError = dynamic_cast<const itk::ExceptionObject *>(&e))
  {
    text = itkError->GetDescription();
  }
  else
  {
    text = e.what();
  }
  const std::string prefix = "ITK ERROR: ";
  if (text.rfind(prefix, 0) == 0)
  {
    const auto end = text.find("): ");
    text = end == std::string::npos ? text.substr(prefix.size()) : text.substr(end + 3);
  }
  std::string result;
  for (const char c : text)
  {
    const bool space = std::isspace(static_cast<unsigned char>(c)) != 0;
    if (space && (result.empty() || result.back() == ' '))
    {
      continue;
    }
    result += space ? ' ' : c;
  }
  while (!result.empty() && result.back() == ' ')
  {
    result.pop_back();
  }
  return result;
}

[[noreturn]] void Fail(const fs::path & path, const std::string & what)
{
  throw std::runtime_error(path.string() + ": " + what);
}

using detail::ConsoleCapture;

/** MetaIO reports a short pixel block on the console and carries on; catch it here instead. */
void CheckMetaImageComplete(const fs::path & path, itk::ImageIOBase * io)
{
  auto * metaIO = dynamic_cast<itk::MetaImageIO *>(io);
  if (!metaIO)
  {
    return;
  }
  const MetaImage * meta = metaIO->GetMetaImagePointer();
  const bool compressed = meta->CompressedData();
  const std::string dataFile = meta->ElementDataFileName();
  std::uintmax_t expected = compressed ? 0 : static_cast<std::uintmax_t>(io->GetImageSizeInBytes());
  std::uintmax_t available = 0;
  std::error_code error;
  if (dataFile == "LOCAL")
  {
    // The pixels follow the line that names ElementDataFile, which MetaIO requires to be the last of the header.
    std::ifstream in(path, std::ios::binary);
    std::string line;
    std::uintmax_t offset = 0;
    while (std::getline(in, line))
    {
      offset += line.size() + 1;
      if (compressed && line.compare(0, 18, "CompressedDataSize") == 0)
      {
        const auto equals = line.find('=');
        if (equals != std::string::npos)
        {
          expected = std::strtoull(line.c_str() + equals + 1, nullptr, 10);
        }
      }
      if (line.compare(0, 15, "ElementDataFile") == 0)
      {
        break;
      }
    }
    const std::uintmax_t size = fs::file_size(path, error);
    available = size > offset ? size - offset : 0;
  }
  else if (!compressed && dataFile.find_first_of("% ") == std::string::npos && dataFile.rfind("LIST", 0) != 0)
  {
    fs::path data(dataFile);
    if (data.is_relative())
    {
      data = path.parent_path() / data;
    }
    if (!fs::exists(data, error))
    {
      Fail(path, "its pixel data file " + data.string() + " does not exist");
    }
    const std::uintmax_t size = fs::file_size(data, error);
    const std::uintmax_t header = meta->HeaderSize() > 0 ? static_cast<std::uintmax_t>(meta->HeaderSize()) : 0;
    available = size > header ? size - header : 0;
  }
  if (available < expected)
  {
    Fail(path, "truncated: " + std::to_string(available) + " bytes of pixel data, expected " +
                 std::to_string(expected));
  }
}

/** Opens the file's header and checks that it holds a 2-D image (or a 3-D one with a single slice). */
itk::ImageIOBase::Pointer InspectImage(const fs::path & path)
{
  std::error_code error;
  if (!fs::exists(path, error))
  {
    Fail(path, "no such file");
  }
  if (fs::is_directory(path, error))
  {
    Fail(path, "is a folder, not an image file");
  }
  ConsoleCapture console;
  itk::ImageIOBase::Pointer io =
    itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    Fail(path, "not an image file in a format this build can read");
  }
  try
  {
    io->SetFileName(path.string());
    io->ReadImageInformation();
  }
  catch (const std::exception & e)
  {
    Fail(path, "cannot read the image header: " + console.Reason(OneLine(e)));
  }
  const unsigned int dimensions = io->GetNumberOfDimensions();
  if (dimensions < 2)
  {
    Fail(path, "expected a 2-D image, got a " + std::to_string(dimensions) + "-D one");
  }
  for (unsigned int d = 2; d < dimensions; ++d)
  {
    if (io->GetDimensions(d) > 1)
    {
      if (dimensions == 3)
      {
        Fail(path, "expected a 2-D image, got a 3-D volume of " + std::to_string(io->GetDimensions(2)) + " slices");
      }
      Fail(path, "expected a 2-D image, got a " + std::to_string(dimensions) + "-D image");
    }
  }
  CheckMetaImageComplete(path, io);
  return io;
}

/** Reads a file of 2 or 3 dimensions (the third of size one) into a 2-D image of TPixel. */
template <typename TPixel>
typename itk::Image<TPixel, ImageDimension>::Pointer ReadAs2D(const fs::path & path, unsigned int fileDimensions)
{
  using Image2D = itk::Image<TPixel, ImageDimension>;
  ConsoleCapture console;
  try
  {
    if (fileDimensions == 2)
    {
      auto reader = itk::ImageFileReader<Image2D>::New();
      reader->SetFileName(path.string());
      reader->Update();
      typename Image2D::Pointer image = reader->GetOutput();
      image->DisconnectPipeline();
      return image;
    }
    using Image3D = itk::Image<TPixel, 3>;
    auto reader = itk::ImageFileReader<Image3D>::New();
    reader->SetFileName(path.string());
    reader->UpdateOutputInformation();
    auto region = reader->GetOutput()->GetLargestPossibleRegion();
    region.SetSize(2, 0);
    auto extract = itk::ExtractImageFilter<Image3D, Image2D>::New();
    extract->SetInput(reader->GetOutput());
    extract->SetExtractionRegion(region);
    extract->SetDirectionCollapseToSubmatrix();
    extract->Update();
    typename Image2D::Pointer image = extract->GetOutput();
    image->DisconnectPipeline();
    return image;
  }
  catch (const std::exception & e)
  {
    Fail(path, "cannot read the image: " + console.Reason(OneLine(e)));
  }
}

template <typename TImage>
void WriteWithITK(const TImage * image, const fs::path & path)
{
  AtomicOutput output(path);
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(image);
  writer->SetFileName(output.TemporaryPath().string());
  writer->SetUseCompression(!HasSuffix(path, { ".png", ".jpg", ".jpeg" }));
  try
  {
    writer->Update();
  }
  catch (const std::exception & e)
  {
    Fail(path, "cannot write: " + OneLine(e));
  }
  output.Commit();
}

double Tolerance(const itk::ImageBase<ImageDimension> * image)
{
  const auto spacing = image->GetSpacing();
  return 1e-4 * std::min(std::abs(spacing[0]), std::abs(spacing[1]));
}

} // namespace

void detail::CheckMetaImageDataComplete(const fs::path & path, itk::ImageIOBase * io)
{
  CheckMetaImageComplete(path, io);
}

ImageType::Pointer ReadImage(const fs::path & path)
{
  const itk::ImageIOBase::Pointer io = InspectImage(path);
  return ReadAs2D<float>(path, io->GetNumberOfDimensions());
}

void WriteImage(const ImageType * image, const fs::path & path)
{
  if (!image)
  {
    throw std::invalid_argument("WriteImage: no image to write to " + path.string());
  }
  if (IsEightBitFormat(path))
  {
    using EightBitImageType = itk::Image<unsigned char, ImageDimension>;
    auto eightBit = EightBitImageType::New();
    eightBit->CopyInformation(image);
    eightBit->SetRegions(image->GetBufferedRegion());
    eightBit->Allocate();
    itk::ImageRegionConstIterator<ImageType> in(image, image->GetBufferedRegion());
    itk::ImageRegionIterator<EightBitImageType> out(eightBit, image->GetBufferedRegion());
    for (; !in.IsAtEnd(); ++in, ++out)
    {
      const float value = in.Get();
      out.Set(std::isfinite(value) ? static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L)) : 0);
    }
    WriteWithITK(eightBit.GetPointer(), path);
    return;
  }
  WriteWithITK(image, path);
}

DisplacementFieldType::Pointer ReadDisplacementField(const fs::path & path)
{
  if (IsTransformFormat(path))
  {
    std::error_code error;
    if (!fs::exists(path, error))
    {
      Fail(path, "no such file");
    }
    char signature[8] = {};
    std::ifstream(path, std::ios::binary).read(signature, sizeof(signature));
    if (std::string(signature, sizeof(signature)) != std::string("\x89HDF\r\n\x1a\n", 8))
    {
      Fail(path, "not an HDF5 transform file");
    }
    using ReaderType = itk::TransformFileReaderTemplate<float>;
    auto reader = ReaderType::New();
    reader->SetFileName(path.string());
    try
    {
      reader->Update();
    }
    catch (const std::exception & e)
    {
      Fail(path, "cannot read the transform: " + OneLine(e));
    }
    const auto * transforms = reader->GetTransformList();
    if (!transforms || transforms->empty())
    {
      Fail(path, "the file holds no transform");
    }
    itk::TransformBaseTemplate<float> * transform = transforms->front().GetPointer();
    using CompositeType = itk::CompositeTransform<float, ImageDimension>;
    if (auto * composite = dynamic_cast<CompositeType *>(transform))
    {
      if (composite->GetNumberOfTransforms() == 1)
      {
        transform = composite->GetNthTransform(0).GetPointer();
      }
    }
    if (transforms->size() != 1 || !dynamic_cast<TransformType *>(transform))
    {
      Fail(path, std::string("expected one 2-D displacement field transform, got ") +
                   (transforms->size() == 1 ? transform->GetNameOfClass() : "several transforms"));
    }
    const auto * field = static_cast<TransformType *>(transform)->GetDisplacementField();
    if (!field)
    {
      Fail(path, "the displacement field transform holds no field");
    }
    auto copy = DisplacementFieldType::New();
    copy->Graft(field);
    return copy;
  }

  const itk::ImageIOBase::Pointer io = InspectImage(path);
  const unsigned int components = io->GetNumberOfComponents();
  if (components == 2)
  {
    return ReadAs2D<VectorType>(path, io->GetNumberOfDimensions());
  }
  if (components == 3)
  {
    using Vector3Type = itk::Vector<float, 3>;
    auto field3 = ReadAs2D<Vector3Type>(path, io->GetNumberOfDimensions());
    auto field = DisplacementFieldType::New();
    field->CopyInformation(field3);
    field->SetRegions(field3->GetBufferedRegion());
    field->Allocate();
    itk::ImageRegionConstIterator<itk::Image<Vector3Type, ImageDimension>> in(field3, field3->GetBufferedRegion());
    itk::ImageRegionIterator<DisplacementFieldType> out(field, field->GetBufferedRegion());
    double largest = 0.0;
    double largestZ = 0.0;
    for (; !in.IsAtEnd(); ++in, ++out)
    {
      const Vector3Type & v = in.Value();
      largest = std::max({ largest, std::abs(double(v[0])), std::abs(double(v[1])) });
      largestZ = std::max(largestZ, std::abs(double(v[2])));
      VectorType u;
      u[0] = v[0];
      u[1] = v[1];
      out.Set(u);
    }
    if (largestZ > 1e-6 * std::max(1.0, largest))
    {
      std::ostringstream message;
      message << "a 2-D field needs z components of zero, found up to " << largestZ;
      Fail(path, message.str());
    }
    return field;
  }
  Fail(path, "expected a displacement field of 2-D vectors, got " + std::to_string(components) +
               " component(s) per pixel");
}

void WriteDisplacementField(const DisplacementFieldType * field, const fs::path & path)
{
  if (!field)
  {
    throw std::invalid_argument("WriteDisplacementField: no field to write to " + path.string());
  }
  if (IsSlicerFieldFormat(path))
  {
    using Field3Type = itk::Image<itk::Vector<float, 3>, 3>;
    auto field3 = Field3Type::New();
    const auto size2 = field->GetBufferedRegion().GetSize();
    Field3Type::SizeType size = { { size2[0], size2[1], 1 } };
    field3->SetRegions(size);
    Field3Type::SpacingType spacing;
    Field3Type::PointType origin;
    Field3Type::DirectionType direction;
    direction.SetIdentity();
    for (unsigned int i = 0; i < 2; ++i)
    {
      spacing[i] = field->GetSpacing()[i];
      origin[i] = field->GetOrigin()[i];
      for (unsigned int j = 0; j < 2; ++j)
      {
        direction[i][j] = field->GetDirection()[i][j];
      }
    }
    spacing[2] = 1.0;
    origin[2] = 0.0;
    field3->SetSpacing(spacing);
    field3->SetOrigin(origin);
    field3->SetDirection(direction);
    field3->Allocate();
    const VectorType * in = field->GetBufferPointer();
    itk::Vector<float, 3> * out = field3->GetBufferPointer();
    for (std::size_t i = 0; i < field->GetBufferedRegion().GetNumberOfPixels(); ++i)
    {
      out[i][0] = in[i][0];
      out[i][1] = in[i][1];
      out[i][2] = 0.0f;
    }
    WriteWithITK(field3.GetPointer(), path);
    return;
  }
  if (!IsTransformFormat(path))
  {
    WriteWithITK(field, path);
    return;
  }
  // The transform keeps its own copy so that the caller's field is never modified.
  auto copy = DisplacementFieldType::New();
  copy->CopyInformation(field);
  copy->SetRegions(field->GetBufferedRegion());
  copy->Allocate();
  itk::ImageRegionConstIterator<DisplacementFieldType> in(field, field->GetBufferedRegion());
  itk::ImageRegionIterator<DisplacementFieldType> out(copy, copy->GetBufferedRegion());
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    out.Set(in.Get());
  }
  auto transform = TransformType::New();
  transform->SetDisplacementField(copy);

  AtomicOutput output(path);
  auto writer = itk::TransformFileWriterTemplate<float>::New();
  writer->SetInput(transform);
  writer->SetFileName(output.TemporaryPath().string());
  writer->SetUseCompression(true);
  try
  {
    writer->Update();
  }
  catch (const std::exception & e)
  {
    Fail(path, "cannot write the transform: " + OneLine(e));
  }
  output.Commit();
}

ImageType::Pointer WithFinitePixels(const ImageType * image)
{
  if (!image)
  {
    throw std::invalid_argument("WithFinitePixels: missing image");
  }
  float background = std::numeric_limits<float>::max();
  bool nonFinite = false;
  itk::ImageRegionConstIterator<ImageType> read(image, image->GetBufferedRegion());
  for (; !read.IsAtEnd(); ++read)
  {
    const float value = read.Get();
    if (std::isfinite(value))
    {
      background = std::min(background, value);
    }
    else
    {
      nonFinite = true;
    }
  }
  if (!nonFinite)
  {
    return const_cast<ImageType *>(image);
  }
  if (background == std::numeric_limits<float>::max())
  {
    background = 0.0F; // no finite pixel at all
  }
  auto copy = ImageType::New();
  copy->CopyInformation(image);
  copy->SetRegions(image->GetBufferedRegion());
  copy->Allocate();
  itk::ImageRegionIterator<ImageType> write(copy, copy->GetBufferedRegion());
  for (read.GoToBegin(); !read.IsAtEnd(); ++read, ++write)
  {
    write.Set(std::isfinite(read.Get()) ? read.Get() : background);
  }
  return copy;
}


ImageType::Pointer ResampleOntoGrid(const ImageType * moving, const ImageType * fixed)
{
  if (!moving || !fixed)
  {
    throw std::invalid_argument("ResampleOntoGrid: missing image");
  }
  if (SameGrid(moving, fixed))
  {
    return const_cast<ImageType *>(moving);
  }
  auto resample = itk::ResampleImageFilter<ImageType, ImageType>::New();
  resample->SetInput(moving);
  resample->SetInterpolator(itk::LinearInterpolateImageFunction<ImageType, double>::New());
  resample->SetOutputParametersFromImage(fixed);
  resample->SetDefaultPixelValue(0.0f);
  resample->Update();
  ImageType::Pointer result = resample->GetOutput();
  result->DisconnectPipeline();
  return result;
}

bool SameGrid(const itk::ImageBase<ImageDimension> * a, const itk::ImageBase<ImageDimension> * b)
{
  if (!a || !b)
  {
    return false;
  }
  if (a->GetLargestPossibleRegion() != b->GetLargestPossibleRegion())
  {
    return false;
  }
  const double tolerance = std::min(Tolerance(a), Tolerance(b));
  for (unsigned int i = 0; i < ImageDimension; ++i)
  {
    // Spacing relative to itself, origin relative to the pixel size.
    if (std::abs(a->GetSpacing()[i] - b->GetSpacing()[i]) > 1e-4 * std::abs(a->GetSpacing()[i]) ||
        std::abs(a->GetOrigin()[i] - b->GetOrigin()[i]) > tolerance)
    {
      return false;
    }
    for (unsigned int j = 0; j < ImageDimension; ++j)
    {
      if (std::abs(a->GetDirection()[i][j] - b->GetDirection()[i][j]) > 1e-4)
      {
        return false;
      }
    }
  }
  return true;
}

} // namespace uraft

#include "uraftIGTLMessages.h"

#include <igtlTimeStamp.h>
#include <igtl_image.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace uraft::live
{
namespace
{

template <typename T>
void CopyPixels(const void * data, float * out, std::size_t count)
{
  const T * in = static_cast<const T *>(data);
  for (std::size_t i = 0; i < count; ++i)
  {
    out[i] = static_cast<float>(in[i]);
  }
}

void Stamp(igtl::MessageBase * message, double timestamp)
{
  auto stamp = igtl::TimeStamp::New();
  stamp->SetTime(timestamp);
  message->SetTimeStamp(stamp);
}

/** The LPS matrix (columns: unit axes i, j, k; translation: the image centre) of a 2-D grid. */
void GridMatrix(const itk::ImageBase<2> * grid, igtl::Matrix4x4 & matrix)
{
  igtl::IdentityMatrix(matrix);
  const auto direction = grid->GetDirection();
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  itk::ContinuousIndex<double, 2> centreIndex;
  centreIndex[0] = 0.5 * (static_cast<double>(size[0]) - 1.0);
  centreIndex[1] = 0.5 * (static_cast<double>(size[1]) - 1.0);
  itk::Point<double, 2> centre;
  grid->TransformContinuousIndexToPhysicalPoint(centreIndex, centre);
  for (unsigned int row = 0; row < 2; ++row)
  {
    matrix[row][0] = static_cast<float>(direction[row][0]);
    matrix[row][1] = static_cast<float>(direction[row][1]);
    matrix[row][3] = static_cast<float>(centre[row]);
  }
}

igtl::ImageMessage::Pointer NewFloatImage(const itk::ImageBase<2> * grid, int components, const igtl::Matrix4x4 & matrix,
                                          int coordinateSystem, const std::string & device, double timestamp)
{
  const auto size = grid->GetLargestPossibleRegion().GetSize();
  auto message = igtl::ImageMessage::New();
  message->SetDimensions(static_cast<int>(size[0]), static_cast<int>(size[1]), 1);
  message->SetSpacing(static_cast<float>(grid->GetSpacing()[0]), static_cast<float>(grid->GetSpacing()[1]), 1.0f);
  message->SetScalarType(igtl::ImageMessage::TYPE_FLOAT32);
  message->SetNumComponents(components);
  message->SetCoordinateSystem(coordinateSystem);
  message->SetDeviceName(device.c_str());
  igtl::Matrix4x4 copy;
  std::memcpy(copy, matrix, sizeof(copy));
  message->SetMatrix(copy);
  Stamp(message, timestamp);
  message->AllocateScalars();
  return message;
}

} // namespace

ReceivedFrame
ToReceivedFrame(igtl::ImageMessage * message)
{
  int dimensions[3];
  message->GetDimensions(dimensions);
  if (dimensions[2] != 1 || message->GetNumComponents() != 1)
  {
    throw std::runtime_error("the IMAGE message is not one 2-D slice of one component");
  }
  const int64_t pixelBytes = static_cast<int64_t>(dimensions[0]) * dimensions[1] * message->GetScalarSize();
  if (dimensions[0] < 1 || dimensions[1] < 1 || message->GetPackBodySize() < IGTL_IMAGE_HEADER_SIZE + pixelBytes)
  {
    throw std::runtime_error("the IMAGE message's body is shorter than its pixels");
  }
  ReceivedFrame frame;
  frame.device = message->GetDeviceName();
  frame.coordinateSystem = message->GetCoordinateSystem();
  message->GetMatrix(frame.matrix);
  auto stamp = igtl::TimeStamp::New();
  message->GetTimeStamp(stamp);
  frame.timestamp = stamp->GetTimeStamp();

  float spacing[3];
  message->GetSpacing(spacing);
  const double flip = frame.coordinateSystem == igtl::ImageMessage::COORDINATE_RAS ? -1.0 : 1.0; // RAS to LPS
  ImageType::DirectionType direction;
  ImageType::SpacingType itkSpacing;
  for (unsigned int column = 0; column < 2; ++column)
  {
    itkSpacing[column] = spacing[column] > 0.0f ? spacing[column] : 1.0;
    double norm = 0.0;
    for (unsigned int row = 0; row < 2; ++row)
    {
      direction[row][column] = flip * frame.matrix[row][column];
      norm += direction[row][column] * direction[row][column];
    }
    if (!(norm > 1e-12))
    {
      throw std::runtime_error("the IMAGE message's plane is perpendicular to the 2-D frame");
    }
    for (unsigned int row = 0; row < 2; ++row)
    {
      direction[row][column] /= std::sqrt(norm);
    }
  }
  ImageType::PointType origin;
  for (unsigned int row = 0; row < 2; ++row)
  {
    origin[row] = flip * frame.matrix[row][3];
    for (unsigned int column = 0; column < 2; ++column)
    {
      origin[row] -= direction[row][column] * itkSpacing[column] * 0.5 * (dimensions[column] - 1.0);
    }
  }
  auto image = ImageType::New();
  ImageType::RegionType region;
  region.SetSize({ { static_cast<itk::SizeValueType>(dimensions[0]), static_cast<itk::SizeValueType>(dimensions[1]) } });
  image->SetRegions(region);
  image->SetSpacing(itkSpacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate();
  const std::size_t count = static_cast<std::size_t>(dimensions[0]) * static_cast<std::size_t>(dimensions[1]);
  const void * pixels = message->GetScalarPointer();
  float * out = image->GetBufferPointer();
  switch (message->GetScalarType())
  {
    case igtl::ImageMessage::TYPE_INT8: CopyPixels<igtlInt8>(pixels, out, count); break;
    case igtl::ImageMessage::TYPE_UINT8: CopyPixels<igtlUint8>(pixels, out, count); break;
    case igtl::ImageMessage::TYPE_INT16: CopyPixels<igtlInt16>(pixels, out, count); break;
    case igtl::ImageMessage::TYPE_UINT16: CopyPixels<igtlUint16>(pixels, out, count); break;
    case igtl::ImageMessage::TYPE_INT32: CopyPixels<igtlInt32>(pixels, out, count); break;
    case igtl::ImageMessage::TYPE_UINT32: CopyPixels<igtlUint32>(pixels, out, count); break;
    case igtl::ImageMessage::TYPE_FLOAT32: CopyPixels<igtlFloat32>(pixels, out, count); break;
    case igtl::ImageMessage::TYPE_FLOAT64: CopyPixels<igtlFloat64>(pixels, out, count); break;
    default: throw std::runtime_error("the IMAGE message has an unknown scalar type");
  }
  frame.image = image;
  return frame;
}

igtl::ImageMessage::Pointer
ToImageMessage(const ImageType * image, const ReceivedFrame & like, const std::string & device)
{
  auto message = NewFloatImage(image, 1, like.matrix, like.coordinateSystem, device, like.timestamp);
  std::memcpy(message->GetScalarPointer(), image->GetBufferPointer(), message->GetImageSize());
  return message;
}

igtl::ImageMessage::Pointer
ToImageMessage(const DisplacementFieldType * field, const ReceivedFrame & like, const std::string & device)
{
  auto message = NewFloatImage(field, 3, like.matrix, like.coordinateSystem, device, like.timestamp);
  auto * out = static_cast<float *>(message->GetScalarPointer());
  const VectorType * in = field->GetBufferPointer();
  const std::size_t count = field->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < count; ++i)
  {
    out[3 * i] = in[i][0];
    out[3 * i + 1] = in[i][1];
    out[3 * i + 2] = 0.0f;
  }
  return message;
}

igtl::ImageMessage::Pointer
ToImageMessage(const ImageType * image, const std::string & device, double timestamp)
{
  igtl::Matrix4x4 matrix;
  GridMatrix(image, matrix);
  auto message = NewFloatImage(image, 1, matrix, igtl::ImageMessage::COORDINATE_LPS, device, timestamp);
  std::memcpy(message->GetScalarPointer(), image->GetBufferPointer(), message->GetImageSize());
  return message;
}

igtl::TransformMessage::Pointer
ToTranslationMessage(const VectorType & displacement, const std::string & device, double timestamp)
{
  igtl::Matrix4x4 matrix;
  igtl::IdentityMatrix(matrix);
  matrix[0][3] = -displacement[0]; // LPS to RAS
  matrix[1][3] = -displacement[1];
  auto message = igtl::TransformMessage::New();
  message->SetDeviceName(device.c_str());
  message->SetMatrix(matrix);
  Stamp(message, timestamp);
  return message;
}

igtl::StringMessage::Pointer
ToStringMessage(const std::string & text, const std::string & device, double timestamp)
{
  auto message = igtl::StringMessage::New();
  message->SetDeviceName(device.c_str());
  message->SetString(text.c_str());
  Stamp(message, timestamp);
  return message;
}

bool
SendMessage(igtl::Socket * socket, igtl::MessageBase * message)
{
  message->Pack();
  return socket->Send(message->GetPackPointer(), static_cast<int>(message->GetPackSize())) != 0;
}

} // namespace uraft::live

#include "uraftIGTLMessages.h"

#include <igtlMessageHeader.h>

#include <gtest/gtest.h>

#include <cstring>

using namespace uraft;
using namespace uraft::live;

namespace
{

/** A 2-D image on a rotated, anisotropic grid, its pixels numbered. */
ImageType::Pointer RotatedImage()
{
  auto image = ImageType::New();
  image->SetRegions(ImageType::SizeType{ { 7, 5 } });
  ImageType::SpacingType spacing;
  spacing[0] = 0.3;
  spacing[1] = 0.5;
  image->SetSpacing(spacing);
  ImageType::PointType origin;
  origin[0] = -4.0;
  origin[1] = 12.5;
  image->SetOrigin(origin);
  ImageType::DirectionType direction;
  const double angle = 0.4;
  direction[0][0] = std::cos(angle);
  direction[0][1] = -std::sin(angle);
  direction[1][0] = std::sin(angle);
  direction[1][1] = std::cos(angle);
  image->SetDirection(direction);
  image->Allocate();
  for (std::size_t i = 0; i < image->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
  {
    image->GetBufferPointer()[i] = static_cast<float>(i);
  }
  return image;
}

/** The message as the other end of a socket reads it: its header, then its body. */
igtl::ImageMessage::Pointer Transmitted(igtl::MessageBase * sent)
{
  sent->Pack();
  auto header = igtl::MessageHeader::New();
  header->InitPack();
  std::memcpy(header->GetPackPointer(), sent->GetPackPointer(), header->GetPackSize());
  header->Unpack();
  auto received = igtl::ImageMessage::New();
  received->SetMessageHeader(header);
  received->AllocatePack();
  std::memcpy(received->GetPackBodyPointer(), static_cast<const char *>(sent->GetPackPointer()) + header->GetPackSize(),
              received->GetPackBodySize());
  EXPECT_TRUE(received->Unpack(1) & igtl::MessageHeader::UNPACK_BODY);
  return received;
}

} // namespace

TEST(IGTLMessages, AFrameKeepsItsPixelsGeometryAndTimeStamp)
{
  const auto image = RotatedImage();
  const ReceivedFrame frame = ToReceivedFrame(Transmitted(ToImageMessage(image, "Image", 12.25)));
  EXPECT_EQ(frame.device, "Image");
  EXPECT_NEAR(frame.timestamp, 12.25, 1e-6);
  ASSERT_EQ(frame.image->GetLargestPossibleRegion(), image->GetLargestPossibleRegion());
  for (unsigned int d = 0; d < 2; ++d)
  {
    EXPECT_NEAR(frame.image->GetSpacing()[d], image->GetSpacing()[d], 1e-6);
    EXPECT_NEAR(frame.image->GetOrigin()[d], image->GetOrigin()[d], 1e-5);
    for (unsigned int e = 0; e < 2; ++e)
    {
      EXPECT_NEAR(frame.image->GetDirection()[d][e], image->GetDirection()[d][e], 1e-6);
    }
  }
  EXPECT_EQ(std::memcmp(frame.image->GetBufferPointer(), image->GetBufferPointer(), 35 * sizeof(float)), 0);
}

TEST(IGTLMessages, ARASImageIsTurnedIntoLPS)
{
  // A 3 x 3 image of 1 mm pixels centred at RAS (10, 20), axes along R and A: its first pixel lies at LPS (-9, -19).
  auto message = igtl::ImageMessage::New();
  message->SetDimensions(3, 3, 1);
  message->SetSpacing(1.0f, 1.0f, 1.0f);
  message->SetScalarTypeToUint8();
  message->SetCoordinateSystem(igtl::ImageMessage::COORDINATE_RAS);
  igtl::Matrix4x4 matrix;
  igtl::IdentityMatrix(matrix);
  matrix[0][3] = 10.0f;
  matrix[1][3] = 20.0f;
  message->SetMatrix(matrix);
  message->AllocateScalars();
  std::memset(message->GetScalarPointer(), 7, 9);
  const ReceivedFrame frame = ToReceivedFrame(Transmitted(message));
  EXPECT_NEAR(frame.image->GetOrigin()[0], -9.0, 1e-6);
  EXPECT_NEAR(frame.image->GetOrigin()[1], -19.0, 1e-6);
  EXPECT_NEAR(frame.image->GetDirection()[0][0], -1.0, 1e-6);
  EXPECT_EQ(frame.image->GetBufferPointer()[4], 7.0f);
}

TEST(IGTLMessages, ResultsReuseTheInputsGeometry)
{
  const ReceivedFrame input = ToReceivedFrame(Transmitted(ToImageMessage(RotatedImage(), "Image", 3.5)));
  auto field = DisplacementFieldType::New();
  field->CopyInformation(input.image);
  field->SetRegions(input.image->GetLargestPossibleRegion());
  field->Allocate();
  VectorType u;
  u[0] = 0.25f;
  u[1] = -0.5f;
  field->FillBuffer(u);
  auto message = Transmitted(ToImageMessage(field, input, "Displacement"));
  EXPECT_EQ(message->GetNumComponents(), 3);
  EXPECT_EQ(message->GetScalarType(), igtl::ImageMessage::TYPE_FLOAT32);
  const auto * values = static_cast<const float *>(message->GetScalarPointer());
  EXPECT_EQ(values[0], 0.25f);
  EXPECT_EQ(values[1], -0.5f);
  EXPECT_EQ(values[2], 0.0f);
  const ReceivedFrame compensated = ToReceivedFrame(Transmitted(ToImageMessage(input.image, input, "Compensated")));
  EXPECT_NEAR(compensated.timestamp, 3.5, 1e-6);
  EXPECT_NEAR(compensated.image->GetOrigin()[0], input.image->GetOrigin()[0], 1e-5);
}

TEST(IGTLMessages, ATranslationIsSentInRAS)
{
  VectorType u;
  u[0] = 1.5f;
  u[1] = -2.0f;
  auto message = ToTranslationMessage(u, "TrackedPoint", 1.0);
  igtl::Matrix4x4 matrix;
  message->GetMatrix(matrix);
  EXPECT_EQ(matrix[0][3], -1.5f);
  EXPECT_EQ(matrix[1][3], 2.0f);
  EXPECT_EQ(matrix[2][3], 0.0f);
}

TEST(IGTLMessages, AVolumeIsNotAFrame)
{
  auto message = igtl::ImageMessage::New();
  message->SetDimensions(4, 4, 2);
  message->SetScalarTypeToUint8();
  message->AllocateScalars();
  EXPECT_THROW(ToReceivedFrame(Transmitted(message)), std::runtime_error);
}

#ifndef uraftSequenceHeader_h
#define uraftSequenceHeader_h

// The PLUS-style header of a 2D+t sequence file (frame time stamps, the stack's geometry), shared by the sequence
// readers and writers.

#include "uraftImageTypes.h"

#include "itkMetaDataObject.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace uraft::detail
{

/** PLUS names frames with at least four digits. */
inline std::string
TimestampKey(std::size_t frame)
{
  char key[64];
  std::snprintf(key, sizeof(key), "Seq_Frame%04zu_Timestamp", frame);
  return key;
}

/** Shortest text that reads back as the same double. */
inline std::string
ExactText(double value)
{
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

/** Time stamps of `frames` frames from PLUS header lines; empty unless every frame has a valid one. */
inline std::vector<double>
TimestampsFromDictionary(const itk::MetaDataDictionary & dictionary, std::size_t frames)
{
  std::vector<double> timestamps;
  timestamps.reserve(frames);
  for (std::size_t i = 0; i < frames; ++i)
  {
    std::string text;
    if (!itk::ExposeMetaData<std::string>(dictionary, TimestampKey(i), text))
    {
      return {};
    }
    char * end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !std::isfinite(value))
    {
      return {};
    }
    timestamps.push_back(value);
  }
  return timestamps;
}

inline void
AddTimestamps(itk::MetaDataDictionary & dictionary, const std::vector<double> & timestamps)
{
  for (std::size_t i = 0; i < timestamps.size(); ++i)
  {
    itk::EncapsulateMetaData<std::string>(dictionary, TimestampKey(i), ExactText(timestamps[i]));
  }
}

inline double
MeanInterval(const std::vector<double> & timestamps)
{
  if (timestamps.size() < 2)
  {
    return 1.0;
  }
  const double interval = (timestamps.back() - timestamps.front()) / static_cast<double>(timestamps.size() - 1);
  return interval > 0.0 && std::isfinite(interval) ? interval : 1.0;
}

/** Copies the in-plane geometry of a 2-D grid into the first two axes of a 3-D one; the third axis is time. */
template <typename TImage3>
void
SetStackGeometry(TImage3 * image, const itk::ImageBase<2> * frame, std::size_t frames, double interval)
{
  typename TImage3::SizeType size;
  size[0] = frame->GetLargestPossibleRegion().GetSize()[0];
  size[1] = frame->GetLargestPossibleRegion().GetSize()[1];
  size[2] = frames;
  image->SetRegions(size);
  typename TImage3::SpacingType spacing;
  typename TImage3::PointType origin;
  typename TImage3::DirectionType direction;
  direction.SetIdentity();
  for (unsigned a = 0; a < 2; ++a)
  {
    spacing[a] = frame->GetSpacing()[a];
    origin[a] = frame->GetOrigin()[a];
    for (unsigned b = 0; b < 2; ++b)
    {
      direction[a][b] = frame->GetDirection()[a][b];
    }
  }
  spacing[2] = interval;
  origin[2] = 0.0;
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
}

/** The in-plane geometry (2x2 block) of a 3-D grid. */
template <typename TImage2, typename TImage3>
typename TImage2::Pointer
MakeFrame(const TImage3 * image)
{
  auto frame = TImage2::New();
  typename TImage2::SizeType size;
  typename TImage2::SpacingType spacing;
  typename TImage2::PointType origin;
  typename TImage2::DirectionType direction;
  for (unsigned a = 0; a < 2; ++a)
  {
    size[a] = image->GetLargestPossibleRegion().GetSize()[a];
    spacing[a] = image->GetSpacing()[a];
    origin[a] = image->GetOrigin()[a];
    for (unsigned b = 0; b < 2; ++b)
    {
      direction[a][b] = image->GetDirection()[a][b];
    }
  }
  frame->SetRegions(size);
  frame->SetSpacing(spacing);
  frame->SetOrigin(origin);
  frame->SetDirection(direction);
  frame->Allocate();
  return frame;
}

} // namespace uraft::detail

#endif

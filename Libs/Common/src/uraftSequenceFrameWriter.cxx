#include "uraftSequenceFrameWriter.h"

#include "uraftSequenceHeader.h"

#include "itkImageFileWriter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uraft
{
namespace
{

/** Frame `index` of the stack as a 3-D image whose buffer is that slice alone, pasted into the file. */
template <typename TPixel>
void
PasteFrame(const std::filesystem::path & path, const ImageType * frame, std::size_t index,
           const std::vector<double> & timestamps)
{
  using Image3 = itk::Image<TPixel, 3>;
  auto slice = Image3::New();
  detail::SetStackGeometry(slice.GetPointer(), frame, timestamps.size(), detail::MeanInterval(timestamps));
  auto region = slice->GetLargestPossibleRegion();
  region.SetIndex(2, static_cast<itk::IndexValueType>(index));
  region.SetSize(2, 1);
  slice->SetBufferedRegion(region);
  slice->SetRequestedRegion(region);
  slice->Allocate();
  const float * in = frame->GetBufferPointer();
  const std::size_t pixels = frame->GetLargestPossibleRegion().GetNumberOfPixels();
  std::transform(in, in + pixels, slice->GetBufferPointer(), [](float value) {
    if constexpr (std::is_same_v<TPixel, unsigned char>)
    {
      return static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L));
    }
    else
    {
      return value;
    }
  });
  if (index == 0)
  {
    detail::AddTimestamps(slice->GetMetaDataDictionary(), timestamps); // the header is written with the first frame
  }
  itk::ImageIORegion ioRegion(3);
  for (unsigned axis = 0; axis < 3; ++axis)
  {
    ioRegion.SetIndex(axis, region.GetIndex(axis));
    ioRegion.SetSize(axis, region.GetSize(axis));
  }
  auto writer = itk::ImageFileWriter<Image3>::New();
  writer->SetInput(slice);
  writer->SetFileName(path.string());
  writer->SetUseCompression(false); // ITK pastes into uncompressed files only
  writer->SetIORegion(ioRegion);
  writer->Update();
}

} // namespace

SequenceFrameWriter::SequenceFrameWriter(const std::filesystem::path & path, const ImageType * geometry,
                                         std::vector<double> timestamps, bool asUInt8)
  : m_Geometry(geometry)
  , m_Timestamps(std::move(timestamps))
  , m_UInt8(asUInt8)
{
  if (!geometry || m_Timestamps.empty())
  {
    throw std::invalid_argument("SequenceFrameWriter: no frame grid or no time stamps");
  }
  auto extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extension != ".mha")
  {
    throw std::runtime_error("cannot write " + path.string() + " frame by frame: only .mha files are streamed");
  }
  m_Output = std::make_unique<AtomicOutput>(path);
}

SequenceFrameWriter::~SequenceFrameWriter() = default;

void
SequenceFrameWriter::WriteFrame(const ImageType * frame)
{
  if (m_Written >= m_Timestamps.size())
  {
    throw std::logic_error("SequenceFrameWriter: more frames than time stamps");
  }
  const auto & grid = m_Geometry->GetLargestPossibleRegion();
  if (frame->GetLargestPossibleRegion() != grid || frame->GetSpacing() != m_Geometry->GetSpacing() ||
      frame->GetOrigin() != m_Geometry->GetOrigin() || frame->GetDirection() != m_Geometry->GetDirection())
  {
    throw std::invalid_argument("SequenceFrameWriter: frame " + std::to_string(m_Written) + " lies on another grid");
  }
  try
  {
    if (m_UInt8)
    {
      PasteFrame<unsigned char>(m_Output->TemporaryPath(), frame, m_Written, m_Timestamps);
    }
    else
    {
      PasteFrame<float>(m_Output->TemporaryPath(), frame, m_Written, m_Timestamps);
    }
  }
  catch (const itk::ExceptionObject & error)
  {
    throw std::runtime_error("cannot write " + m_Output->Target().string() + ": " + error.GetDescription());
  }
  ++m_Written;
}

void
SequenceFrameWriter::Commit()
{
  if (m_Written != m_Timestamps.size())
  {
    throw std::logic_error("SequenceFrameWriter: " + std::to_string(m_Written) + " of " +
                           std::to_string(m_Timestamps.size()) + " frames written");
  }
  m_Output->Commit();
}

} // namespace uraft

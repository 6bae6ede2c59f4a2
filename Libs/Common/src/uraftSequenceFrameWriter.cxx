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

/** Frame `index` of the stack as a 3-D image whose buffer is that slice alone, pasted into the file; the first
 *  frame written creates the file, with the header and its time stamps. */
template <typename TPixel, typename TFrame>
void
PasteFrame(const std::filesystem::path & path, const TFrame * frame, std::size_t index,
           const std::vector<double> & timestamps, bool first)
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
  const auto * in = frame->GetBufferPointer();
  const std::size_t pixels = frame->GetLargestPossibleRegion().GetNumberOfPixels();
  std::transform(in, in + pixels, slice->GetBufferPointer(), [](const typename TFrame::PixelType & value) {
    if constexpr (std::is_same_v<TPixel, unsigned char>)
    {
      return static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L));
    }
    else
    {
      return value;
    }
  });
  if (first)
  {
    detail::AddTimestamps(slice->GetMetaDataDictionary(), timestamps); // later pastes keep the header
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

SequenceFrameWriter::SequenceFrameWriter(const std::filesystem::path & path, const itk::ImageBase<2> * geometry,
                                         std::vector<double> timestamps, Pixel pixel)
  : m_Timestamps(std::move(timestamps))
  , m_Pixel(pixel)
  , m_Written(m_Timestamps.size(), false)
{
  if (!geometry || m_Timestamps.empty())
  {
    throw std::invalid_argument("SequenceFrameWriter: no frame grid or no time stamps");
  }
  m_Geometry = ImageType::New();
  m_Geometry->CopyInformation(geometry);
  m_Geometry->SetRegions(geometry->GetLargestPossibleRegion());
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
SequenceFrameWriter::CheckFrame(std::size_t index, const itk::ImageBase<2> * frame, bool displacement) const
{
  if (displacement != (m_Pixel == Pixel::Displacement))
  {
    throw std::logic_error(displacement ? "SequenceFrameWriter: a field for a sequence of scalar frames"
                                        : "SequenceFrameWriter: a scalar frame for a sequence of fields");
  }
  if (index >= m_Timestamps.size())
  {
    throw std::out_of_range("SequenceFrameWriter: frame " + std::to_string(index) + " of a sequence of " +
                            std::to_string(m_Timestamps.size()));
  }
  if (m_Written[index])
  {
    throw std::logic_error("SequenceFrameWriter: frame " + std::to_string(index) + " written twice");
  }
  if (frame->GetLargestPossibleRegion() != m_Geometry->GetLargestPossibleRegion() ||
      frame->GetSpacing() != m_Geometry->GetSpacing() || frame->GetOrigin() != m_Geometry->GetOrigin() ||
      frame->GetDirection() != m_Geometry->GetDirection())
  {
    throw std::invalid_argument("SequenceFrameWriter: frame " + std::to_string(index) + " lies on another grid");
  }
}

void
SequenceFrameWriter::Written(std::size_t index)
{
  m_Written[index] = true;
  ++m_Count;
}

void
SequenceFrameWriter::WriteFrame(std::size_t index, const ImageType * frame)
{
  CheckFrame(index, frame, false);
  try
  {
    if (m_Pixel == Pixel::UInt8)
    {
      PasteFrame<unsigned char>(m_Output->TemporaryPath(), frame, index, m_Timestamps, m_Count == 0);
    }
    else
    {
      PasteFrame<float>(m_Output->TemporaryPath(), frame, index, m_Timestamps, m_Count == 0);
    }
  }
  catch (const itk::ExceptionObject & error)
  {
    throw std::runtime_error("cannot write " + m_Output->Target().string() + ": " + error.GetDescription());
  }
  Written(index);
}

void
SequenceFrameWriter::WriteField(std::size_t index, const DisplacementFieldType * field)
{
  CheckFrame(index, field, true);
  try
  {
    PasteFrame<VectorType>(m_Output->TemporaryPath(), field, index, m_Timestamps, m_Count == 0);
  }
  catch (const itk::ExceptionObject & error)
  {
    throw std::runtime_error("cannot write " + m_Output->Target().string() + ": " + error.GetDescription());
  }
  Written(index);
}

void
SequenceFrameWriter::Commit()
{
  if (m_Count != m_Timestamps.size())
  {
    throw std::logic_error("SequenceFrameWriter: " + std::to_string(m_Count) + " of " +
                           std::to_string(m_Timestamps.size()) + " frames written");
  }
  m_Output->Commit();
}

} // namespace uraft

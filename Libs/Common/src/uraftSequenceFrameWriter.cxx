#include "uraftSequenceFrameWriter.h"

#include "uraftMetaImageSlices.h"
#include "uraftSequenceHeader.h"

#include "itkImageFileWriter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace uraft
{
namespace
{

/** The pixels of `frame` as the file stores them: 8-bit gray levels rounded and clamped, or as they are. */
template <typename TPixel, typename TFrame>
void
ConvertPixels(const TFrame * frame, TPixel * out)
{
  const auto * in = frame->GetBufferPointer();
  const std::size_t pixels = frame->GetLargestPossibleRegion().GetNumberOfPixels();
  std::transform(in, in + pixels, out, [](const typename TFrame::PixelType & value) {
    if constexpr (std::is_same_v<TPixel, unsigned char>)
    {
      return static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L));
    }
    else
    {
      return value;
    }
  });
}

/** Writes, through ITK, a MetaImage of the stack's geometry at `path` that holds `frame` as its first slice, without
 *  time stamps: the header the file's is made from. */
template <typename TPixel, typename TFrame>
void
WriteGeometryHeader(const std::filesystem::path & path, const TFrame * frame, const std::vector<double> & timestamps)
{
  using Image3 = itk::Image<TPixel, 3>;
  auto slice = Image3::New();
  detail::SetStackGeometry(slice.GetPointer(), frame, timestamps.size(), detail::MeanInterval(timestamps));
  auto region = slice->GetLargestPossibleRegion();
  region.SetSize(2, 1);
  slice->SetBufferedRegion(region);
  slice->SetRequestedRegion(region);
  slice->Allocate();
  ConvertPixels(frame, slice->GetBufferPointer());
  itk::ImageIORegion ioRegion(3);
  for (unsigned axis = 0; axis < 3; ++axis)
  {
    ioRegion.SetIndex(axis, region.GetIndex(axis));
    ioRegion.SetSize(axis, region.GetSize(axis));
  }
  auto writer = itk::ImageFileWriter<Image3>::New();
  writer->SetInput(slice);
  writer->SetFileName(path.string());
  writer->SetUseCompression(false);
  writer->SetIORegion(ioRegion); // the header of the whole stack, and one slice of data
  writer->Update();
}

/** The file at `path`, of `timestamps.size()` zero frames on `frame`'s grid, ready for its slices. ITK writes the
 *  geometry; the time stamps, a line a frame, are added here (uraftMetaImageSlices.h says why). */
template <typename TPixel, typename TFrame>
std::unique_ptr<detail::MetaImageSlices>
CreateSequenceFile(const std::filesystem::path & path, const TFrame * frame, const std::vector<double> & timestamps)
{
  // The output folder must hold only the file at Commit: ITK's header goes, whatever happens.
  struct Removal
  {
    std::filesystem::path path;
    ~Removal()
    {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
  } header{ path.parent_path() / ("header-" + path.filename().string()) };
  WriteGeometryHeader<TPixel>(header.path, frame, timestamps);
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < timestamps.size(); ++i)
  {
    lines.push_back(detail::TimestampKey(i) + " = " + detail::ExactText(timestamps[i]));
  }
  const std::size_t sliceBytes = frame->GetLargestPossibleRegion().GetNumberOfPixels() * sizeof(TPixel);
  return std::make_unique<detail::MetaImageSlices>(
    detail::MetaImageSlices::Create(path, header.path, lines, sliceBytes, timestamps.size()));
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

template <typename TPixel, typename TFrame>
void
SequenceFrameWriter::Put(std::size_t index, const TFrame * frame)
{
  try
  {
    if (!m_Slices)
    {
      m_Slices = CreateSequenceFile<TPixel>(m_Output->TemporaryPath(), frame, m_Timestamps);
    }
    if constexpr (std::is_same_v<TPixel, typename TFrame::PixelType>)
    {
      m_Slices->Write(index, frame->GetBufferPointer());
    }
    else
    {
      std::vector<TPixel> slice(frame->GetLargestPossibleRegion().GetNumberOfPixels());
      ConvertPixels(frame, slice.data());
      m_Slices->Write(index, slice.data());
    }
  }
  catch (const itk::ExceptionObject & error)
  {
    throw std::runtime_error("cannot write " + m_Output->Target().string() + ": " + error.GetDescription());
  }
  catch (const std::exception & error)
  {
    throw std::runtime_error("cannot write " + m_Output->Target().string() + ": " + error.what());
  }
}

void
SequenceFrameWriter::WriteFrame(std::size_t index, const ImageType * frame)
{
  CheckFrame(index, frame, false);
  if (m_Pixel == Pixel::UInt8)
  {
    Put<unsigned char>(index, frame);
  }
  else
  {
    Put<float>(index, frame);
  }
  Written(index);
}

void
SequenceFrameWriter::WriteField(std::size_t index, const DisplacementFieldType * field)
{
  CheckFrame(index, field, true);
  Put<VectorType>(index, field);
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

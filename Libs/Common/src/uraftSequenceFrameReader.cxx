#include "uraftSequenceFrameReader.h"

#include "uraftReaderConsole.h"
#include "uraftSequenceHeader.h"

#include "itkImageFileReader.h"
#include "itkImageIOFactory.h"
#include "itkMetaImageIO.h"
#include "itkNrrdImageIO.h"

#include <algorithm>
#include <stdexcept>

namespace uraft
{
namespace
{

/** Frame `index` of the file as a float 2-D image, through a reader that asks only for its slice. */
template <typename TPixel>
ImageType::Pointer
ReadSlice(const std::filesystem::path & path, itk::ImageIOBase * io, std::size_t index)
{
  using Image3 = itk::Image<TPixel, 3>;
  auto reader = itk::ImageFileReader<Image3>::New();
  reader->SetImageIO(io);
  reader->SetFileName(path.string());
  reader->UpdateOutputInformation();
  auto region = reader->GetOutput()->GetLargestPossibleRegion();
  region.SetIndex(2, static_cast<itk::IndexValueType>(index));
  region.SetSize(2, 1);
  reader->GetOutput()->SetRequestedRegion(region);
  reader->Update();
  const Image3 * slice = reader->GetOutput();
  auto frame = detail::MakeFrame<ImageType>(slice);
  const std::size_t pixels = frame->GetLargestPossibleRegion().GetNumberOfPixels();
  itk::Index<3> first;
  first.Fill(0);
  first[2] = static_cast<itk::IndexValueType>(index);
  const TPixel * in = &slice->GetPixel(first);
  std::copy(in, in + pixels, frame->GetBufferPointer());
  return frame;
}

} // namespace

SequenceFrameReader::SequenceFrameReader(const std::filesystem::path & path, double frameRate)
  : m_Path(path)
{
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
  {
    throw std::runtime_error("cannot read " + path.string() + ": no such file");
  }
  detail::ConsoleCapture console;
  m_IO = itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::IOFileModeEnum::ReadMode);
  const bool streamable = dynamic_cast<itk::MetaImageIO *>(m_IO.GetPointer()) != nullptr ||
                          dynamic_cast<itk::NrrdImageIO *>(m_IO.GetPointer()) != nullptr;
  if (!m_IO || !streamable)
  {
    throw std::runtime_error("cannot read " + path.string() +
                             " frame by frame: not a MetaImage or NRRD sequence (read it whole instead)");
  }
  try
  {
    m_IO->SetFileName(path.string());
    m_IO->ReadImageInformation();
    detail::CheckMetaImageDataComplete(path, m_IO);
  }
  catch (const itk::ExceptionObject & exception)
  {
    throw std::runtime_error("cannot read " + path.string() + ": " + console.Reason(exception.GetDescription()));
  }
  if (m_IO->GetNumberOfDimensions() != 3 || m_IO->GetNumberOfComponents() != 1)
  {
    throw std::runtime_error("cannot read " + path.string() + " frame by frame: not a 3-D scalar 2D+t sequence");
  }
  m_UInt8 = m_IO->GetComponentType() == itk::IOComponentEnum::UCHAR;
  m_Streamed = m_IO->CanStreamRead();
  const std::size_t frames = m_IO->GetDimensions(2);
  m_Timestamps = detail::TimestampsFromDictionary(m_IO->GetMetaDataDictionary(), frames);
  if (m_Timestamps.empty())
  {
    for (std::size_t k = 0; k < frames; ++k)
    {
      m_Timestamps.push_back(static_cast<double>(k) * m_IO->GetSpacing(2));
    }
  }
  if (frameRate > 0.0)
  {
    const double start = m_Timestamps.front();
    for (std::size_t k = 0; k < frames; ++k)
    {
      m_Timestamps[k] = start + static_cast<double>(k) / frameRate;
    }
  }
}

ImageType::Pointer
SequenceFrameReader::ReadFrame(std::size_t index) const
{
  if (index >= NumberOfFrames())
  {
    throw std::out_of_range("frame " + std::to_string(index) + " of a sequence of " +
                            std::to_string(NumberOfFrames()) + " frames");
  }
  detail::ConsoleCapture console;
  try
  {
    return m_UInt8 ? ReadSlice<unsigned char>(m_Path, m_IO, index) : ReadSlice<float>(m_Path, m_IO, index);
  }
  catch (const itk::ExceptionObject & exception)
  {
    throw std::runtime_error("cannot read frame " + std::to_string(index) + " of " + m_Path.string() + ": " +
                             console.Reason(exception.GetDescription()));
  }
}

} // namespace uraft

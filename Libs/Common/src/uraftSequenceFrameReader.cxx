#include "uraftSequenceFrameReader.h"

#include "uraftMetaImageSlices.h"
#include "uraftReaderConsole.h"
#include "uraftSequenceHeader.h"

#include "itkImageFileReader.h"
#include "itkImageIOFactory.h"
#include "itkMetaImageIO.h"
#include "itkNrrdImageIO.h"

#include <zlib.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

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

/** A new folder of its own in the temporary folder. */
std::filesystem::path NewTemporaryFolder()
{
  std::string pattern = (std::filesystem::temp_directory_path() / "uraft-sequence-XXXXXX").string();
  if (!::mkdtemp(pattern.data()))
  {
    throw std::runtime_error("cannot create a folder in " + std::filesystem::temp_directory_path().string());
  }
  return pattern;
}

/** Writes `path`, a MetaImage with compressed data, as an uncompressed MetaImage `copy` (the same header, its data
 *  inflated by zlib in a single pass of bounded memory), and checks that it holds `bytes` bytes of data. */
void InflateMetaImage(const std::filesystem::path & path, const std::filesystem::path & copy, std::size_t bytes)
{
  std::ifstream in(path, std::ios::binary);
  std::ofstream out(copy, std::ios::binary);
  // The header: "Key = value" lines up to ElementDataFile, after which LOCAL data starts.
  std::filesystem::path dataFile;
  for (std::string line; std::getline(in, line);)
  {
    const auto [key, value] = detail::HeaderKeyAndValue(line);
    if (key == "CompressedDataSize")
    {
      continue; // no longer true, and not needed
    }
    if (key == "CompressedData")
    {
      out << "CompressedData = False\n";
      continue;
    }
    if (key == "ElementDataFile")
    {
      dataFile = value == "LOCAL" ? std::filesystem::path() : path.parent_path() / value;
      out << "ElementDataFile = LOCAL\n";
      break;
    }
    out << line << '\n';
  }
  std::ifstream external;
  if (!dataFile.empty())
  {
    external.open(dataFile, std::ios::binary);
  }
  std::istream & data = dataFile.empty() ? static_cast<std::istream &>(in) : external;
  if (!data)
  {
    throw std::runtime_error("cannot read the data of " + path.string());
  }

  z_stream stream{};
  if (inflateInit2(&stream, 15 + 32) != Z_OK) // zlib or gzip, as MetaIO reads it
  {
    throw std::runtime_error("cannot inflate " + path.string() + ": zlib failed to start");
  }
  constexpr std::size_t Chunk = 1 << 20;
  std::vector<unsigned char> input(Chunk);
  std::vector<unsigned char> output(Chunk);
  std::size_t written = 0;
  int status = Z_OK;
  while (status != Z_STREAM_END)
  {
    data.read(reinterpret_cast<char *>(input.data()), static_cast<std::streamsize>(Chunk));
    stream.next_in = input.data();
    stream.avail_in = static_cast<uInt>(data.gcount());
    if (stream.avail_in == 0)
    {
      break; // the data ends before the stream does
    }
    do
    {
      stream.next_out = output.data();
      stream.avail_out = static_cast<uInt>(Chunk);
      status = inflate(&stream, Z_NO_FLUSH);
      if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR)
      {
        inflateEnd(&stream);
        throw std::runtime_error("cannot read " + path.string() + ": its compressed data is corrupt");
      }
      const std::size_t produced = Chunk - stream.avail_out;
      out.write(reinterpret_cast<const char *>(output.data()), static_cast<std::streamsize>(produced));
      written += produced;
    } while (stream.avail_out == 0 && status != Z_STREAM_END);
  }
  inflateEnd(&stream);
  out.close();
  if (!out)
  {
    throw std::runtime_error("cannot inflate " + path.string() + " into " + copy.string() + " (is the disk full?)");
  }
  if (status != Z_STREAM_END || written != bytes)
  {
    throw std::runtime_error("cannot read " + path.string() + ": its compressed data is truncated (" +
                             std::to_string(written) + " of " + std::to_string(bytes) + " bytes)");
  }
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
  if (!m_Streamed && dynamic_cast<itk::MetaImageIO *>(m_IO.GetPointer()))
  {
    m_InflatedCopy.path = NewTemporaryFolder(); // removed by its member's destructor should this constructor throw
    m_Path = m_InflatedCopy.path / "sequence.mha";
    InflateMetaImage(path, m_Path, static_cast<std::size_t>(m_IO->GetImageSizeInBytes()));
    try
    {
      m_IO = itk::MetaImageIO::New();
      m_IO->SetFileName(m_Path.string());
      m_IO->ReadImageInformation();
      m_Streamed = m_IO->CanStreamRead();
    }
    catch (const itk::ExceptionObject & exception)
    {
      throw std::runtime_error("cannot read " + path.string() + ": " + console.Reason(exception.GetDescription()));
    }
  }
  const bool rawPixels = m_IO->GetComponentType() == itk::IOComponentEnum::UCHAR ||
                         m_IO->GetComponentType() == itk::IOComponentEnum::FLOAT;
  if (m_Streamed && rawPixels && dynamic_cast<itk::MetaImageIO *>(m_IO.GetPointer()) && frames > 0)
  {
    const std::size_t sliceBytes = m_IO->GetDimensions(0) * m_IO->GetDimensions(1) * m_IO->GetComponentSize();
    if (auto slices = detail::MetaImageSlices::Open(m_Path, sliceBytes))
    {
      const ImageType::Pointer first = ReadFrame(0); // through ITK: the frames' geometry as ITK reads it
      m_FrameGrid = ImageType::New();
      m_FrameGrid->CopyInformation(first);
      m_FrameGrid->SetRegions(first->GetLargestPossibleRegion());
      m_Slices = std::make_unique<detail::MetaImageSlices>(*slices);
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

SequenceFrameReader::~SequenceFrameReader() = default;

SequenceFrameReader::OwnedFolder::~OwnedFolder()
{
  if (!path.empty())
  {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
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
  if (m_Slices)
  {
    auto frame = ImageType::New();
    frame->CopyInformation(m_FrameGrid);
    frame->SetRegions(m_FrameGrid->GetLargestPossibleRegion());
    frame->Allocate();
    const std::size_t pixels = frame->GetLargestPossibleRegion().GetNumberOfPixels();
    try
    {
      if (m_UInt8)
      {
        std::vector<unsigned char> slice(pixels);
        m_Slices->Read(index, slice.data());
        std::copy(slice.begin(), slice.end(), frame->GetBufferPointer());
      }
      else
      {
        m_Slices->Read(index, frame->GetBufferPointer());
      }
    }
    catch (const std::runtime_error & error)
    {
      throw std::runtime_error("cannot read frame " + std::to_string(index) + " of " + m_Path.string() + ": " +
                               error.what());
    }
    return frame;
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

#include "uraftSequenceIO.h"

#include "uraftAtomicOutput.h"
#include "uraftReaderConsole.h"
#include "uraftSequenceHeader.h"

#include "itkGDCMImageIO.h"
#include "itkGDCMSeriesFileNames.h"
#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkImageSeriesReader.h"
#include "itkJoinSeriesImageFilter.h"
#include "itkMetaDataObject.h"
#include "itkUnaryGeneratorImageFilter.h"
#include "itkVectorImage.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace uraft
{
namespace
{

using detail::AddTimestamps;
using detail::MakeFrame;
using detail::MeanInterval;
using detail::SetStackGeometry;
using detail::TimestampsFromDictionary;

using UInt8SequenceImageType = itk::Image<unsigned char, 3>;

std::string
LowerCaseName(const std::filesystem::path & path)
{
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  return name;
}

bool
EndsWith(const std::string & text, const std::string & suffix)
{
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool
IsVideo(const std::filesystem::path & path)
{
  const std::string name = LowerCaseName(path);
  for (const char * extension : { ".mp4", ".avi", ".mov", ".m4v", ".mkv" })
  {
    if (EndsWith(name, extension))
    {
      return true;
    }
  }
  return false;
}

bool
IsMetaOrNrrd(const std::filesystem::path & path)
{
  const std::string name = LowerCaseName(path);
  return EndsWith(name, ".mha") || EndsWith(name, ".mhd") || EndsWith(name, ".nrrd") || EndsWith(name, ".nhdr");
}

void
CheckReadable(const std::filesystem::path & path)
{
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
  {
    throw std::runtime_error("cannot read " + path.string() + ": no such file");
  }
}

/** Writes through AtomicOutput. Compression pays for 8-bit images; float data (speckle, displacements) barely
 *  compresses and would only slow writing down. With `streamDivisions` > 1, formats that can (uncompressed
 *  MetaImage) pull the image from its pipeline and write it in that many pieces. */
template <typename TImage>
void
WriteAtomically(const TImage * image, const std::filesystem::path & path, bool compress, unsigned streamDivisions = 1)
{
  AtomicOutput output(path);
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(image);
  writer->SetFileName(output.TemporaryPath().string());
  writer->SetUseCompression(compress);
  writer->SetNumberOfStreamDivisions(streamDivisions); // formats that cannot stream are written in one piece
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw std::runtime_error("cannot write " + path.string() + ": " + error.GetDescription());
  }
  output.Commit();
}

/** The file as a 3-D image of this pixel type, through an ImageIO that has read its header. */
template <typename TImage3>
typename TImage3::Pointer
ReadImage(const std::filesystem::path & path, itk::ImageIOBase * io)
{
  auto reader = itk::ImageFileReader<TImage3>::New();
  reader->SetImageIO(io);
  reader->SetFileName(path.string());
  reader->Update();
  return reader->GetOutput();
}

/** PLUS `.igs.nrrd` files mark the frame axis as a `list` kind, which ITK reads as the pixel components of a 2-D
 *  image; the components become the frames. */
SequenceImageType::Pointer
ReadListAxisSequence(const std::filesystem::path & path, itk::ImageIOBase * io)
{
  using ListImageType = itk::VectorImage<float, 2>;
  auto reader = itk::ImageFileReader<ListImageType>::New();
  reader->SetImageIO(io);
  reader->SetFileName(path.string());
  reader->Update();
  ListImageType::Pointer list = reader->GetOutput();
  const std::size_t frames = list->GetNumberOfComponentsPerPixel();
  auto image = SequenceImageType::New();
  SetStackGeometry(image.GetPointer(), list.GetPointer(), frames, 1.0);
  image->Allocate();
  const std::size_t pixels = list->GetLargestPossibleRegion().GetNumberOfPixels();
  const float * in = list->GetBufferPointer();
  float * out = image->GetBufferPointer();
  for (std::size_t p = 0; p < pixels; ++p)
  {
    for (std::size_t k = 0; k < frames; ++k)
    {
      out[k * pixels + p] = in[p * frames + k];
    }
  }
  return image;
}

/** OpenCV's video backends (FFmpeg, GStreamer) print their complaints about a file straight on the standard error
 *  stream, a dozen lines for a file that is not a video; while a video is opened and read, file descriptor 2
 *  goes to a scratch file instead, so that a module's error stays one line. */
class StandardErrorSilenced
{
public:
  StandardErrorSilenced()
  {
    std::cerr.flush();
    std::fflush(stderr);
    m_Saved = ::dup(STDERR_FILENO);
    m_Scratch = std::tmpfile();
    if (m_Saved >= 0 && m_Scratch)
    {
      ::dup2(::fileno(m_Scratch), STDERR_FILENO);
    }
  }
  ~StandardErrorSilenced()
  {
    std::cerr.flush();
    std::fflush(stderr);
    if (m_Saved >= 0)
    {
      ::dup2(m_Saved, STDERR_FILENO);
      ::close(m_Saved);
    }
    if (m_Scratch)
    {
      std::fclose(m_Scratch);
    }
  }
  StandardErrorSilenced(const StandardErrorSilenced &) = delete;
  StandardErrorSilenced & operator=(const StandardErrorSilenced &) = delete;

private:
  int m_Saved = -1;
  std::FILE * m_Scratch = nullptr;
};

ImageSequence
ReadVideo(const std::filesystem::path & path)
{
  const StandardErrorSilenced silenced;
  cv::VideoCapture capture(path.string());
  if (!capture.isOpened())
  {
    throw std::runtime_error("cannot read " + path.string() + ": not a readable video");
  }
  double fps = capture.get(cv::CAP_PROP_FPS);
  if (!(fps > 0.0) || !std::isfinite(fps))
  {
    fps = 1.0;
  }
  ImageSequence sequence;
  cv::Mat frame;
  cv::Mat gray;
  while (capture.read(frame) && !frame.empty())
  {
    if (frame.channels() == 3)
    {
      cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
    }
    else if (frame.channels() == 4)
    {
      cv::cvtColor(frame, gray, cv::COLOR_BGRA2GRAY);
    }
    else
    {
      gray = frame;
    }
    cv::Mat values;
    gray.convertTo(values, CV_32F);
    if (!sequence.frames.empty())
    {
      const auto size = sequence.frames.front()->GetLargestPossibleRegion().GetSize();
      if (size[0] != static_cast<itk::SizeValueType>(values.cols) ||
          size[1] != static_cast<itk::SizeValueType>(values.rows))
      {
        throw std::runtime_error("cannot read " + path.string() + ": frames change size");
      }
    }
    auto image = ImageType::New();
    ImageType::SizeType size;
    size[0] = static_cast<itk::SizeValueType>(values.cols);
    size[1] = static_cast<itk::SizeValueType>(values.rows);
    image->SetRegions(size);
    image->Allocate();
    float * buffer = image->GetBufferPointer();
    for (int row = 0; row < values.rows; ++row)
    {
      std::memcpy(buffer + static_cast<std::size_t>(row) * size[0], values.ptr<float>(row), size[0] * sizeof(float));
    }
    sequence.timestamps.push_back(static_cast<double>(sequence.frames.size()) / fps);
    sequence.frames.push_back(image);
  }
  return sequence;
}

void
WriteVideo(const ImageSequence & sequence, const std::filesystem::path & path)
{
  const std::string name = LowerCaseName(path);
  const int fourcc = EndsWith(name, ".avi") ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                            : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  double fps = sequence.FrameRate();
  if (!(fps > 0.0))
  {
    fps = 1.0;
  }
  const auto size = sequence.frames.front()->GetLargestPossibleRegion().GetSize();
  AtomicOutput output(path);
  {
    cv::VideoWriter writer(output.TemporaryPath().string(), fourcc, fps,
                           cv::Size(static_cast<int>(size[0]), static_cast<int>(size[1])), false);
    if (!writer.isOpened())
    {
      throw std::runtime_error("cannot write " + path.string() + ": no video encoder for this format");
    }
    cv::Mat frame(static_cast<int>(size[1]), static_cast<int>(size[0]), CV_8UC1);
    for (const auto & image : sequence.frames)
    {
      const float * buffer = image->GetBufferPointer();
      for (int row = 0; row < frame.rows; ++row)
      {
        auto * out = frame.ptr<unsigned char>(row);
        for (int column = 0; column < frame.cols; ++column)
        {
          const float value = buffer[static_cast<std::size_t>(row) * size[0] + static_cast<std::size_t>(column)];
          out[column] = static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L));
        }
      }
      writer.write(frame);
    }
  }
  output.Commit();
}

void
CheckFramesAgree(const ImageSequence & sequence)
{
  if (sequence.frames.empty())
  {
    throw std::invalid_argument("empty image sequence");
  }
  if (!sequence.timestamps.empty() && sequence.timestamps.size() != sequence.frames.size())
  {
    throw std::invalid_argument("image sequence has " + std::to_string(sequence.frames.size()) + " frames but " +
                                std::to_string(sequence.timestamps.size()) + " time stamps");
  }
  const auto size = sequence.frames.front()->GetLargestPossibleRegion().GetSize();
  for (const auto & frame : sequence.frames)
  {
    if (!frame || frame->GetLargestPossibleRegion().GetSize() != size)
    {
      throw std::invalid_argument("image sequence frames differ in size");
    }
  }
}

using detail::ConsoleCapture;

/** Throws when GDCM found less pixel data than the header announces (it fills in and carries on). */
void CheckDicomComplete(const ConsoleCapture & console, const std::filesystem::path & path)
{
  if (console.Printed("Incomplete Pixel Data"))
  {
    throw std::runtime_error("cannot read " + path.string() + ": truncated DICOM pixel data");
  }
}

/** The Transfer Syntax UID (0002,0010) of a DICOM file, from its file meta information (explicit VR little endian
 *  after the 128-byte preamble and "DICM"); empty if not found. */
std::string
DicomTransferSyntax(const std::filesystem::path & path)
{
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.seekg(128);
  in.read(magic, 4);
  if (!in || std::string(magic, 4) != "DICM")
  {
    return {};
  }
  for (int element = 0; element < 64 && in; ++element)
  {
    unsigned char head[8];
    if (!in.read(reinterpret_cast<char *>(head), 8))
    {
      break;
    }
    const unsigned group = head[0] | (head[1] << 8);
    const unsigned tag = head[2] | (head[3] << 8);
    if (group != 0x0002)
    {
      break;
    }
    const std::string vr(reinterpret_cast<char *>(head) + 4, 2);
    std::uint32_t length = head[6] | (head[7] << 8);
    if (vr == "OB" || vr == "OW" || vr == "SQ" || vr == "UN" || vr == "UT")
    {
      unsigned char longLength[4];
      in.read(reinterpret_cast<char *>(longLength), 4);
      length = longLength[0] | (longLength[1] << 8) | (longLength[2] << 16) | (std::uint32_t(longLength[3]) << 24);
    }
    if (length > 4096)
    {
      break;
    }
    std::string value(length, '\0');
    in.read(value.data(), length);
    if (tag == 0x0010)
    {
      value.erase(std::find_if(value.begin(), value.end(), [](char c) { return c == '\0' || c == ' '; }), value.end());
      return value;
    }
  }
  return {};
}

/** Uncompressed DICOM holds every pixel byte: a shorter file is truncated. */
void
CheckDicomSize(const std::filesystem::path & path, itk::ImageIOBase * io)
{
  const std::string syntax = DicomTransferSyntax(path);
  if (syntax == "1.2.840.10008.1.2" || syntax == "1.2.840.10008.1.2.1" || syntax == "1.2.840.10008.1.2.2")
  {
    std::error_code error;
    if (std::filesystem::file_size(path, error) < static_cast<std::uintmax_t>(io->GetImageSizeInBytes()))
    {
      throw std::runtime_error("cannot read " + path.string() + ": truncated DICOM pixel data");
    }
  }
}

/** DICOM frame times: the Frame Time (0018,1063), in ms, gives frame k the time k * FrameTime. Empty when the
 *  tag is absent or not a positive number. */
std::vector<double>
TimestampsFromFrameTime(const itk::MetaDataDictionary & dictionary, std::size_t frames)
{
  std::string text;
  if (!itk::ExposeMetaData<std::string>(dictionary, "0018|1063", text))
  {
    return {};
  }
  char * end = nullptr;
  const double milliseconds = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !(milliseconds > 0.0) || !std::isfinite(milliseconds))
  {
    return {};
  }
  std::vector<double> timestamps;
  for (std::size_t k = 0; k < frames; ++k)
  {
    timestamps.push_back(static_cast<double>(k) * milliseconds / 1000.0);
  }
  return timestamps;
}

/** A folder of DICOM files: its first series, one multi-frame file or single-frame files in instance order
 *  (stacked), with frame times from the first file's Frame Time. */
SequenceImageType::Pointer
ReadDicomFolder(const std::filesystem::path & folder, std::vector<double> & timestamps)
{
  ConsoleCapture console;
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(false);
  names->SetDirectory(folder.string());
  const std::vector<std::string> & series = names->GetSeriesUIDs();
  if (series.empty())
  {
    throw std::runtime_error("cannot read " + folder.string() + ": a folder without DICOM images");
  }
  const std::vector<std::string> files = names->GetFileNames(series.front());
  auto io = itk::GDCMImageIO::New();
  SequenceImageType::Pointer image;
  try
  {
    if (files.size() == 1)
    {
      io->SetFileName(files.front());
      io->ReadImageInformation();
      CheckDicomSize(files.front(), io);
      auto reader = itk::ImageFileReader<SequenceImageType>::New();
      reader->SetImageIO(io);
      reader->SetFileName(files.front());
      reader->Update();
      image = reader->GetOutput();
    }
    else
    {
      auto reader = itk::ImageSeriesReader<SequenceImageType>::New();
      reader->SetImageIO(io);
      reader->SetFileNames(files);
      reader->Update();
      image = reader->GetOutput();
    }
  }
  catch (const itk::ExceptionObject & error)
  {
    throw std::runtime_error("cannot read " + folder.string() + ": " + console.Reason(error.GetDescription()));
  }
  CheckDicomComplete(console, folder);
  timestamps = TimestampsFromFrameTime(io->GetMetaDataDictionary(), image->GetLargestPossibleRegion().GetSize()[2]);
  return image;
}

/** The frames of a 3-D image of any scalar pixel type as float frames (see UnstackFrames), one copy each. */
template <typename TImage3>
ImageSequence
UnstackAsFloat(const TImage3 * image, const std::vector<double> & timestamps)
{
  if (!image)
  {
    throw std::invalid_argument("UnstackFrames: no image");
  }
  const auto size = image->GetBufferedRegion().GetSize();
  const std::size_t frames = size[2];
  if (!timestamps.empty() && timestamps.size() != frames)
  {
    throw std::invalid_argument("UnstackFrames: " + std::to_string(frames) + " frames but " +
                                std::to_string(timestamps.size()) + " time stamps");
  }
  ImageSequence sequence;
  const std::size_t pixels = size[0] * size[1];
  for (std::size_t k = 0; k < frames; ++k)
  {
    auto frame = MakeFrame<ImageType>(image);
    const auto * first = image->GetBufferPointer() + k * pixels;
    std::copy(first, first + pixels, frame->GetBufferPointer());
    sequence.frames.push_back(frame);
    sequence.timestamps.push_back(timestamps.empty() ? static_cast<double>(k) * image->GetSpacing()[2]
                                                     : timestamps[k]);
  }
  return sequence;
}

} // namespace

SequenceImageType::Pointer
StackFrames(const ImageSequence & sequence)
{
  CheckFramesAgree(sequence);
  const ImageType * first = sequence.frames.front();
  auto image = SequenceImageType::New();
  SetStackGeometry(image.GetPointer(), first, sequence.frames.size(), MeanInterval(sequence.timestamps));
  image->Allocate();
  const std::size_t pixels = first->GetLargestPossibleRegion().GetNumberOfPixels();
  float * out = image->GetBufferPointer();
  for (std::size_t k = 0; k < sequence.frames.size(); ++k)
  {
    std::memcpy(out + k * pixels, sequence.frames[k]->GetBufferPointer(), pixels * sizeof(float));
  }
  return image;
}

ImageSequence
UnstackFrames(const SequenceImageType * image, const std::vector<double> & timestamps)
{
  return UnstackAsFloat(image, timestamps);
}

ImageSequence
ReadSequence(const std::filesystem::path & path, double frameRate, unsigned minimumFrames)
{
  std::error_code folderError;
  const bool folder = std::filesystem::is_directory(path, folderError);
  if (!folder)
  {
    CheckReadable(path);
  }
  ImageSequence sequence;
  if (folder)
  {
    std::vector<double> timestamps;
    const SequenceImageType::Pointer image = ReadDicomFolder(path, timestamps);
    sequence = UnstackFrames(image, timestamps);
  }
  else if (IsVideo(path))
  {
    sequence = ReadVideo(path);
    sequence.fromUInt8 = true; // decoded to 8-bit gray levels
  }
  else
  {
    ConsoleCapture console;
    auto io = itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::IOFileModeEnum::ReadMode);
    if (!io)
    {
      throw std::runtime_error("cannot read " + path.string() + ": unknown image format");
    }
    SequenceImageType::Pointer image;
    UInt8SequenceImageType::Pointer bytes; // 8-bit files are read as such and converted frame by frame
    bool eightBit = false;
    const bool dicom = dynamic_cast<itk::GDCMImageIO *>(io.GetPointer()) != nullptr;
    try
    {
      io->SetFileName(path.string());
      io->ReadImageInformation();
      if (dicom)
      {
        CheckDicomSize(path, io);
      }
      detail::CheckMetaImageDataComplete(path, io);
      if (io->GetNumberOfDimensions() > 3)
      {
        throw std::runtime_error("cannot read " + path.string() + ": not a 2D+t sequence (" +
                                 std::to_string(io->GetNumberOfDimensions()) + " dimensions)");
      }
      eightBit = io->GetComponentType() == itk::IOComponentEnum::UCHAR && io->GetNumberOfComponents() == 1;
      if (io->GetNumberOfDimensions() == 2 && io->GetNumberOfComponents() > 1 &&
          io->GetPixelType() == itk::IOPixelEnum::VECTOR)
      {
        image = ReadListAxisSequence(path, io);
      }
      else if (eightBit)
      {
        bytes = ReadImage<UInt8SequenceImageType>(path, io);
      }
      else
      {
        image = ReadImage<SequenceImageType>(path, io);
      }
    }
    catch (const itk::ExceptionObject & error)
    {
      throw std::runtime_error("cannot read " + path.string() + ": " + console.Reason(error.GetDescription()));
    }
    const std::size_t frames =
      (image ? image->GetLargestPossibleRegion() : bytes->GetLargestPossibleRegion()).GetSize()[2];
    std::vector<double> timestamps = TimestampsFromDictionary(io->GetMetaDataDictionary(), frames);
    if (dicom)
    {
      CheckDicomComplete(console, path);
    }
    if (timestamps.empty() && dicom)
    {
      timestamps = TimestampsFromFrameTime(io->GetMetaDataDictionary(), frames);
    }
    sequence = image ? UnstackFrames(image, timestamps) : UnstackAsFloat(bytes.GetPointer(), timestamps);
    sequence.fromUInt8 = eightBit;
  }
  if (sequence.frames.size() < minimumFrames || sequence.frames.empty())
  {
    throw std::runtime_error("cannot read " + path.string() + ": " + std::to_string(sequence.frames.size()) +
                             " frame(s), at least " + std::to_string(std::max(minimumFrames, 1u)) + " needed");
  }
  if (frameRate > 0.0)
  {
    const double start = sequence.timestamps.front();
    for (std::size_t k = 0; k < sequence.timestamps.size(); ++k)
    {
      sequence.timestamps[k] = start + static_cast<double>(k) / frameRate;
    }
  }
  return sequence;
}

void
WriteSequence(const ImageSequence & sequence, const std::filesystem::path & path, bool asUInt8, bool compress)
{
  CheckFramesAgree(sequence);
  if (IsVideo(path))
  {
    WriteVideo(sequence, path);
    return;
  }
  std::vector<double> timestamps = sequence.timestamps;
  if (timestamps.empty())
  {
    for (std::size_t k = 0; k < sequence.frames.size(); ++k)
    {
      timestamps.push_back(static_cast<double>(k));
    }
  }
  itk::MetaDataDictionary dictionary;
  if (IsMetaOrNrrd(path))
  {
    AddTimestamps(dictionary, timestamps);
    itk::EncapsulateMetaData<std::string>(dictionary, "UltrasoundImageOrientation", "MF");
  }
  // Joined a few frames at a time as the writer streams them (formats that can), not copied into one volume first.
  auto join = itk::JoinSeriesImageFilter<ImageType, SequenceImageType>::New();
  for (std::size_t k = 0; k < sequence.frames.size(); ++k)
  {
    join->SetInput(static_cast<unsigned>(k), sequence.frames[k]);
  }
  join->SetSpacing(MeanInterval(timestamps));
  join->SetOrigin(0.0);
  const auto divisions = static_cast<unsigned>(std::max<std::size_t>(1, sequence.frames.size() / 16));
  if (asUInt8)
  {
    auto toBytes = itk::UnaryGeneratorImageFilter<SequenceImageType, UInt8SequenceImageType>::New();
    toBytes->SetInput(join->GetOutput());
    toBytes->SetFunctor([](float value) {
      return static_cast<unsigned char>(std::isfinite(value) ? std::clamp(std::lround(value), 0L, 255L) : 0L);
    });
    toBytes->UpdateOutputInformation();
    toBytes->GetOutput()->SetMetaDataDictionary(dictionary);
    WriteAtomically(toBytes->GetOutput(), path, compress, divisions);
  }
  else
  {
    join->UpdateOutputInformation();
    join->GetOutput()->SetMetaDataDictionary(dictionary);
    WriteAtomically(join->GetOutput(), path, false, divisions);
  }
}

void
WriteDisplacementFieldSequence(const DisplacementFieldSequence & sequence, const std::filesystem::path & path)
{
  if (sequence.fields.empty())
  {
    throw std::invalid_argument("empty displacement field sequence");
  }
  if (!sequence.timestamps.empty() && sequence.timestamps.size() != sequence.fields.size())
  {
    throw std::invalid_argument("displacement field sequence has " + std::to_string(sequence.fields.size()) +
                                " fields but " + std::to_string(sequence.timestamps.size()) + " time stamps");
  }
  const DisplacementFieldType * first = sequence.fields.front();
  const auto size = first->GetLargestPossibleRegion().GetSize();
  for (const auto & field : sequence.fields)
  {
    if (!field || field->GetLargestPossibleRegion().GetSize() != size)
    {
      throw std::invalid_argument("displacement field sequence fields differ in size");
    }
  }
  std::vector<double> timestamps = sequence.timestamps;
  if (timestamps.empty())
  {
    for (std::size_t k = 0; k < sequence.fields.size(); ++k)
    {
      timestamps.push_back(static_cast<double>(k));
    }
  }
  auto stack = DisplacementFieldSequenceImageType::New();
  SetStackGeometry(stack.GetPointer(), first, sequence.fields.size(), MeanInterval(timestamps));
  stack->Allocate();
  const std::size_t pixels = size[0] * size[1];
  for (std::size_t k = 0; k < sequence.fields.size(); ++k)
  {
    std::copy_n(sequence.fields[k]->GetBufferPointer(), pixels, stack->GetBufferPointer() + k * pixels);
  }
  if (IsMetaOrNrrd(path))
  {
    itk::MetaDataDictionary dictionary;
    AddTimestamps(dictionary, timestamps);
    stack->SetMetaDataDictionary(dictionary);
  }
  WriteAtomically(stack.GetPointer(), path, false);
}

DisplacementFieldSequence
ReadDisplacementFieldSequence(const std::filesystem::path & path)
{
  CheckReadable(path);
  auto io = itk::ImageIOFactory::CreateImageIO(path.string().c_str(), itk::IOFileModeEnum::ReadMode);
  if (!io)
  {
    throw std::runtime_error("cannot read " + path.string() + ": unknown image format");
  }
  auto reader = itk::ImageFileReader<DisplacementFieldSequenceImageType>::New();
  reader->SetImageIO(io);
  reader->SetFileName(path.string());
  try
  {
    reader->UpdateOutputInformation();
    if (io->GetNumberOfComponents() != 2)
    {
      throw std::runtime_error("cannot read " + path.string() + ": expected 2-component vectors, found " +
                               std::to_string(io->GetNumberOfComponents()));
    }
    reader->Update();
  }
  catch (const itk::ExceptionObject & error)
  {
    throw std::runtime_error("cannot read " + path.string() + ": " + error.GetDescription());
  }
  DisplacementFieldSequenceImageType::Pointer stack = reader->GetOutput();
  const auto size = stack->GetLargestPossibleRegion().GetSize();
  const std::size_t frames = size[2];
  std::vector<double> timestamps = TimestampsFromDictionary(io->GetMetaDataDictionary(), frames);
  DisplacementFieldSequence sequence;
  const std::size_t pixels = size[0] * size[1];
  for (std::size_t k = 0; k < frames; ++k)
  {
    auto field = MakeFrame<DisplacementFieldType>(stack.GetPointer());
    std::copy_n(stack->GetBufferPointer() + k * pixels, pixels, field->GetBufferPointer());
    sequence.fields.push_back(field);
    sequence.timestamps.push_back(timestamps.empty() ? static_cast<double>(k) * stack->GetSpacing()[2]
                                                     : timestamps[k]);
  }
  return sequence;
}

} // namespace uraft

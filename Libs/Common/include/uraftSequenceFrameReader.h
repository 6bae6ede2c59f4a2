#ifndef uraftSequenceFrameReader_h
#define uraftSequenceFrameReader_h

#include "uraftImageTypes.h"

#include "itkImageIOBase.h"

#include <filesystem>
#include <memory>
#include <vector>

namespace uraft
{
namespace detail
{
class MetaImageSlices;
}

/** Reads a 2D+t sequence one frame at a time, so that a recording longer than memory can be processed: a PLUS
 *  `.igs.mha` or a plain 3-D MetaImage or NRRD file. ITK's streamed reading reads only the frame's slice where the
 *  data is uncompressed. ITK cannot stream compressed MetaImage data (PLUS's `CompressedData = True`): such a file is
 *  first inflated, in one pass through zlib, to an uncompressed copy in the temporary folder, read frame by frame
 *  and removed with the reader. Other compressed files cost the whole file for each frame. Uncompressed 8-bit and
 *  float MetaImage frames are read straight from their slice once ITK has read the header, so that a frame costs
 *  the same however long the recording. Frames, geometry and time stamps are those of ReadSequence. */
class SequenceFrameReader
{
public:
  /** Reads the header; `frameRate` > 0 overrides the file's timing. Throws std::runtime_error with a one-line
   *  message for a missing, foreign, truncated or other than 3-D scalar file. */
  explicit SequenceFrameReader(const std::filesystem::path & path, double frameRate = 0.0);
  ~SequenceFrameReader();
  SequenceFrameReader(const SequenceFrameReader &) = delete;
  SequenceFrameReader & operator=(const SequenceFrameReader &) = delete;

  std::size_t NumberOfFrames() const { return m_Timestamps.size(); }
  const std::vector<double> & Timestamps() const { return m_Timestamps; }
  /** Whether the file stores 8-bit gray levels (as ImageSequence::fromUInt8). */
  bool IsUInt8() const { return m_UInt8; }
  /** Whether a frame costs its own slice only (uncompressed data, or a MetaImage inflated to a copy). */
  bool ReadsFrameByFrame() const { return m_Streamed; }

  /** Frame `index` as a float image with the sequence's in-plane geometry; throws std::out_of_range past the end and
   *  std::runtime_error when the file cannot be read. */
  ImageType::Pointer ReadFrame(std::size_t index) const;

private:
  /** A folder removed with its owner, also when the owner's constructor throws; empty for none. */
  struct OwnedFolder
  {
    std::filesystem::path path;
    OwnedFolder() = default;
    OwnedFolder(const OwnedFolder &) = delete;
    OwnedFolder & operator=(const OwnedFolder &) = delete;
    ~OwnedFolder();
  };

  std::filesystem::path m_Path; ///< the file the frames are read from: the input, or its inflated copy
  OwnedFolder m_InflatedCopy;   ///< the copy's folder
  itk::ImageIOBase::Pointer m_IO;
  std::vector<double> m_Timestamps;
  bool m_UInt8 = false;
  bool m_Streamed = false;
  std::unique_ptr<detail::MetaImageSlices> m_Slices; ///< the frames' slices, where they can be read as raw bytes
  ImageType::Pointer m_FrameGrid;                    ///< the frames' geometry, without pixels, for m_Slices
};

} // namespace uraft

#endif

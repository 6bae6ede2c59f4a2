#ifndef uraftFrameSource_h
#define uraftFrameSource_h

#include "uraftImageTypes.h"
#include "uraftSequenceFrameReader.h"

#include <cstddef>
#include <filesystem>
#include <mutex>
#include <optional>
#include <vector>

namespace uraft
{

/** The frames of a 2D+t sequence, by index, for a compensation that holds only the frames it works on. */
class FrameSource
{
public:
  virtual ~FrameSource() = default;
  virtual std::size_t NumberOfFrames() const = 0;
  /** Seconds, one per frame. */
  virtual const std::vector<double> & Timestamps() const = 0;
  /** Frame `index`; callable from several threads at once. */
  virtual ImageType::ConstPointer Frame(std::size_t index) const = 0;
  /** Whether the frames are 8-bit gray levels (ImageSequence::fromUInt8). */
  virtual bool IsUInt8() const = 0;
};

/** The frames of a sequence in memory. */
class InMemoryFrameSource : public FrameSource
{
public:
  explicit InMemoryFrameSource(const ImageSequence & sequence)
    : m_Sequence(sequence)
  {}
  std::size_t NumberOfFrames() const override { return m_Sequence.frames.size(); }
  const std::vector<double> & Timestamps() const override { return m_Sequence.timestamps; }
  ImageType::ConstPointer Frame(std::size_t index) const override { return m_Sequence.frames.at(index).GetPointer(); }
  bool IsUInt8() const override { return m_Sequence.fromUInt8; }

private:
  const ImageSequence & m_Sequence;
};

/** The frames of a sequence file, read one at a time (SequenceFrameReader, which inflates compressed MetaImage data
 *  to a temporary copy first) with non-finite pixels set to 0. A file that cannot be read by slices (compressed
 *  NRRD, videos, DICOM) is read whole once instead, since each slice would cost the whole file. */
class FileFrameSource : public FrameSource
{
public:
  /** `frameRate` > 0 overrides the file's timing. Throws std::runtime_error with a one-line message for a file that
   *  cannot be read. */
  explicit FileFrameSource(const std::filesystem::path & path, double frameRate = 0.0);
  std::size_t NumberOfFrames() const override { return m_Timestamps.size(); }
  const std::vector<double> & Timestamps() const override { return m_Timestamps; }
  ImageType::ConstPointer Frame(std::size_t index) const override;
  bool IsUInt8() const override { return m_UInt8; }
  /** Whether frames are read one at a time (false: the sequence was read whole). */
  bool Streams() const { return m_Reader.has_value(); }

private:
  std::optional<SequenceFrameReader> m_Reader;
  ImageSequence m_Whole;
  std::vector<double> m_Timestamps;
  bool m_UInt8 = false;
  mutable std::mutex m_Lock; // ITK's image IO serves one read at a time
};

} // namespace uraft

#endif

#ifndef uraftSequenceFrameWriter_h
#define uraftSequenceFrameWriter_h

#include "uraftAtomicOutput.h"
#include "uraftImageTypes.h"

#include <filesystem>
#include <memory>
#include <vector>

namespace uraft
{

/** Writes a 2D+t sequence one frame at a time, PLUS-style as WriteSequence does (`Seq_FrameNNNN_Timestamp` lines,
 *  third spacing the mean frame interval), so that memory holds one frame: each frame is pasted into an
 *  uncompressed MetaImage through ITK's streamed writing. The file appears at its path only on Commit(), complete;
 *  a writer destroyed before leaves nothing behind. */
class SequenceFrameWriter
{
public:
  /** A `.mha` file of as many frames as `timestamps`, on the grid of `geometry` (any frame of the sequence),
   *  float or, with `asUInt8`, gray levels rounded and clamped to 0-255. Throws std::runtime_error naming the file
   *  if it cannot be written. */
  SequenceFrameWriter(const std::filesystem::path & path, const ImageType * geometry, std::vector<double> timestamps,
                      bool asUInt8 = false);
  ~SequenceFrameWriter();
  SequenceFrameWriter(const SequenceFrameWriter &) = delete;
  SequenceFrameWriter & operator=(const SequenceFrameWriter &) = delete;

  /** Appends the next frame, which lies on the writer's grid. */
  void WriteFrame(const ImageType * frame);
  std::size_t FramesWritten() const { return m_Written; }
  /** Moves the file into place; throws std::logic_error unless every frame was written. */
  void Commit();

private:
  std::unique_ptr<AtomicOutput> m_Output;
  ImageType::ConstPointer m_Geometry;
  std::vector<double> m_Timestamps;
  bool m_UInt8 = false;
  std::size_t m_Written = 0;
};

} // namespace uraft

#endif

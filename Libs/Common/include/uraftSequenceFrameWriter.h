#ifndef uraftSequenceFrameWriter_h
#define uraftSequenceFrameWriter_h

#include "uraftAtomicOutput.h"
#include "uraftImageTypes.h"

#include <filesystem>
#include <memory>
#include <vector>

namespace uraft
{
namespace detail
{
class MetaImageSlices;
}

/** Writes a 2D+t sequence one frame at a time and in any order, PLUS-style as WriteSequence and
 *  WriteDisplacementFieldSequence do (`Seq_FrameNNNN_Timestamp` lines, third spacing the mean frame interval), so
 *  that memory holds one frame: the file is an uncompressed MetaImage whose header ITK writes, and each frame is
 *  written into its slice directly, at a cost that does not grow with the number of frames. The file appears at its
 *  path only on Commit(), complete; a writer destroyed before leaves nothing behind. */
class SequenceFrameWriter
{
public:
  /** What the file stores. */
  enum class Pixel
  {
    Float,       ///< scalar frames as float
    UInt8,       ///< scalar frames as gray levels rounded and clamped to 0-255
    Displacement ///< displacement fields, 2-component float vectors (mm)
  };

  /** A `.mha` file of as many frames as `timestamps`, on the grid of `geometry` (any frame of the sequence).
   *  Throws std::runtime_error naming the file if it cannot be written. */
  SequenceFrameWriter(const std::filesystem::path & path, const itk::ImageBase<2> * geometry,
                      std::vector<double> timestamps, Pixel pixel = Pixel::Float);
  ~SequenceFrameWriter();
  SequenceFrameWriter(const SequenceFrameWriter &) = delete;
  SequenceFrameWriter & operator=(const SequenceFrameWriter &) = delete;

  /** Frame `index`, a scalar image on the writer's grid (Pixel::Float or Pixel::UInt8). */
  void WriteFrame(std::size_t index, const ImageType * frame);
  /** Field `index`, on the writer's grid (Pixel::Displacement). */
  void WriteField(std::size_t index, const DisplacementFieldType * field);
  std::size_t FramesWritten() const { return m_Count; }
  /** Moves the file into place; throws std::logic_error unless every frame was written. */
  void Commit();

private:
  void CheckFrame(std::size_t index, const itk::ImageBase<2> * frame, bool displacement) const;
  void Written(std::size_t index);
  /** Frame `index` stored as TPixel into its slice; the first one written creates the file. */
  template <typename TPixel, typename TFrame>
  void Put(std::size_t index, const TFrame * frame);

  std::unique_ptr<AtomicOutput> m_Output;
  std::unique_ptr<detail::MetaImageSlices> m_Slices; ///< the file's slices, once the first frame created it
  ImageType::Pointer m_Geometry;
  std::vector<double> m_Timestamps;
  Pixel m_Pixel;
  std::vector<bool> m_Written;
  std::size_t m_Count = 0;
};

} // namespace uraft

#endif

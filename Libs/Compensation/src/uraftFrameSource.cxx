#include "uraftFrameSource.h"

#include "uraftImageIO.h"
#include "uraftSequenceIO.h"

namespace uraft
{

FileFrameSource::FileFrameSource(const std::filesystem::path & path, double frameRate)
{
  try
  {
    m_Reader.emplace(path, frameRate);
    m_Timestamps = m_Reader->Timestamps();
    m_UInt8 = m_Reader->IsUInt8();
    if (m_Reader->ReadsFrameByFrame())
    {
      return;
    }
  }
  catch (const std::runtime_error &)
  {
    // Not a MetaImage or NRRD stack: ReadSequence reads the other formats, or names the problem.
  }
  m_Reader.reset();
  m_Whole = ReadSequence(path, frameRate, 2);
  for (auto & frame : m_Whole.frames)
  {
    frame = WithFinitePixels(frame);
  }
  m_Timestamps = m_Whole.timestamps;
  m_UInt8 = m_Whole.fromUInt8;
}

ImageType::ConstPointer FileFrameSource::Frame(std::size_t index) const
{
  if (!m_Reader)
  {
    return m_Whole.frames.at(index).GetPointer();
  }
  ImageType::Pointer frame;
  {
    const std::lock_guard<std::mutex> lock(m_Lock);
    frame = m_Reader->ReadFrame(index);
  }
  return WithFinitePixels(frame).GetPointer();
}

} // namespace uraft

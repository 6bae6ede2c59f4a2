#ifndef uraftMetaImageSlices_h
#define uraftMetaImageSlices_h

// Shared by the sequence frame reader and writer of this library (not installed).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace uraft::detail
{

/** "Key = value" of a MetaImage header line, both trimmed (a line without "=" is all key). */
std::pair<std::string, std::string> HeaderKeyAndValue(const std::string & line);

/** The slices of an uncompressed MetaImage whose data follows its header (`ElementDataFile = LOCAL`) in this
 *  machine's byte order, read and written as raw bytes. ITK's MetaImageIO parses the whole header again for every
 *  slice it reads or pastes, and holds some 28 kB per header line while it writes one: in a PLUS sequence, with a
 *  time-stamp line per frame, each frame then costs time and memory in proportion to the length of the recording.
 *  The sequence reader and writer let ITK read the header, or write it without the time stamps, and move the
 *  frames here. Safe to use from several threads at once. */
class MetaImageSlices
{
public:
  /** The slices of `sliceBytes` bytes of `path`; nothing where its data is compressed, in another file or in the
   *  other byte order, or where no header is found. */
  static std::optional<MetaImageSlices> Open(const std::filesystem::path & path, std::size_t sliceBytes);

  /** Makes `path` a MetaImage of `slices` zero slices of `sliceBytes` bytes: the header of `header`, a MetaImage
   *  with local uncompressed data as ITK writes one, with `lines` added before its ElementDataFile line. Throws
   *  std::runtime_error where it cannot. */
  static MetaImageSlices Create(const std::filesystem::path & path, const std::filesystem::path & header,
                                const std::vector<std::string> & lines, std::size_t sliceBytes, std::size_t slices);

  /** Copies slice `index` into `buffer`; throws std::runtime_error, with a message for the caller to prefix with
   *  the file's name, where the file ends before it. */
  void Read(std::size_t index, void * buffer) const;
  /** Writes `buffer` as slice `index`; throws std::runtime_error, with such a message, where it cannot. */
  void Write(std::size_t index, const void * buffer) const;

private:
  MetaImageSlices(std::filesystem::path path, std::size_t dataOffset, std::size_t sliceBytes)
    : m_Path(std::move(path))
    , m_DataOffset(dataOffset)
    , m_SliceBytes(sliceBytes)
  {}

  std::filesystem::path m_Path;
  std::size_t m_DataOffset;
  std::size_t m_SliceBytes;
};

} // namespace uraft::detail

#endif

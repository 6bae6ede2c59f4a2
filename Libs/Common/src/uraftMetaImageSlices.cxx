#include "uraftMetaImageSlices.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace uraft::detail
{
namespace
{

bool LittleEndianHost()
{
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/** The header lines of a MetaImage before its ElementDataFile line, the stream left at its data; nothing where the
 *  data is compressed, in another file, behind a HeaderSize or in the other byte order, or where no ElementDataFile
 *  line is found. */
std::optional<std::vector<std::string>> LinesBeforeLocalData(std::istream & in)
{
  // A header has a few lines per frame at most; a file without ElementDataFile within this is not one.
  constexpr std::size_t MaximumHeaderLines = 1u << 22;
  std::vector<std::string> lines;
  std::string line;
  while (lines.size() < MaximumHeaderLines && std::getline(in, line))
  {
    const auto [key, value] = HeaderKeyAndValue(line);
    const bool yes = value == "True" || value == "true" || value == "1";
    if ((key == "CompressedData" && yes) || (key == "HeaderSize" && value != "0") ||
        ((key == "BinaryDataByteOrderMSB" || key == "ElementByteOrderMSB") && yes != !LittleEndianHost()))
    {
      return std::nullopt;
    }
    if (key == "ElementDataFile")
    {
      return value == "LOCAL" ? std::optional<std::vector<std::string>>(std::move(lines)) : std::nullopt;
    }
    lines.push_back(line);
  }
  return std::nullopt;
}

} // namespace

std::pair<std::string, std::string> HeaderKeyAndValue(const std::string & line)
{
  const auto trim = [](std::string text) {
    text.erase(0, text.find_first_not_of(" \t"));
    text.erase(text.find_last_not_of(" \t\r") + 1);
    return text;
  };
  const auto equals = line.find('=');
  if (equals == std::string::npos)
  {
    return { trim(line), {} };
  }
  return { trim(line.substr(0, equals)), trim(line.substr(equals + 1)) };
}

std::optional<MetaImageSlices> MetaImageSlices::Open(const std::filesystem::path & path, std::size_t sliceBytes)
{
  std::ifstream in(path, std::ios::binary);
  if (!LinesBeforeLocalData(in))
  {
    return std::nullopt;
  }
  const auto offset = in.tellg();
  return offset < 0 ? std::nullopt
                    : std::optional<MetaImageSlices>(MetaImageSlices(path, static_cast<std::size_t>(offset), sliceBytes));
}

MetaImageSlices MetaImageSlices::Create(const std::filesystem::path & path, const std::filesystem::path & header,
                                        const std::vector<std::string> & lines, std::size_t sliceBytes,
                                        std::size_t slices)
{
  std::ifstream in(header, std::ios::binary);
  const auto headerLines = LinesBeforeLocalData(in);
  if (!headerLines)
  {
    throw std::runtime_error("no uncompressed MetaImage header in " + header.string());
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  for (const auto & line : *headerLines)
  {
    out << line << '\n';
  }
  for (const auto & line : lines)
  {
    out << line << '\n';
  }
  out << "ElementDataFile = LOCAL\n";
  const auto offset = static_cast<std::size_t>(out.tellp());
  out.close();
  std::error_code error;
  if (out)
  {
    std::filesystem::resize_file(path, offset + sliceBytes * slices, error); // zero slices, sparse where it can
  }
  if (!out || error)
  {
    throw std::runtime_error("the file could not be created (is the disk full?)");
  }
  return MetaImageSlices(path, offset, sliceBytes);
}

void MetaImageSlices::Read(std::size_t index, void * buffer) const
{
  std::ifstream in(m_Path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(m_DataOffset + index * m_SliceBytes));
  in.read(static_cast<char *>(buffer), static_cast<std::streamsize>(m_SliceBytes));
  if (!in || static_cast<std::size_t>(in.gcount()) != m_SliceBytes)
  {
    throw std::runtime_error("the file ends before frame " + std::to_string(index));
  }
}

void MetaImageSlices::Write(std::size_t index, const void * buffer) const
{
  std::fstream out(m_Path, std::ios::binary | std::ios::in | std::ios::out);
  out.seekp(static_cast<std::streamoff>(m_DataOffset + index * m_SliceBytes));
  out.write(static_cast<const char *>(buffer), static_cast<std::streamsize>(m_SliceBytes));
  out.close();
  if (!out)
  {
    throw std::runtime_error("frame " + std::to_string(index) + " could not be written (is the disk full?)");
  }
}

} // namespace uraft::detail

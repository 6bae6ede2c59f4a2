#ifndef uraftReaderConsole_h
#define uraftReaderConsole_h

// Shared by the image and the sequence readers of this library (not installed).

#include "itkImageIOBase.h"

#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

namespace uraft::detail
{

/** ITK's readers (MetaIO, GDCM) print what they dislike (bad headers, short pixel data) on std::cerr, several
 *  lines of it, before they throw or carry on; while a file is read that text is kept here instead, so that a
 *  module's error stays one line. */
class ConsoleCapture
{
public:
  ConsoleCapture()
    : m_Previous(std::cerr.rdbuf(m_Text.rdbuf()))
  {}
  ~ConsoleCapture() { std::cerr.rdbuf(m_Previous); }
  ConsoleCapture(const ConsoleCapture &) = delete;
  ConsoleCapture & operator=(const ConsoleCapture &) = delete;
  /** The first line printed, trimmed, or `otherwise`: often a better reason than the exception's. */
  std::string Reason(const std::string & otherwise) const
  {
    const std::string text = m_Text.str();
    const auto start = text.find_first_not_of(" \t\r\n");
    if (start == std::string::npos)
    {
      return otherwise;
    }
    std::string line = text.substr(start, text.find_first_of("\r\n", start) - start);
    while (!line.empty() && (line.back() == '.' || line.back() == ' '))
    {
      line.pop_back();
    }
    return line.empty() ? otherwise : line;
  }
  /** True if `words` were printed while capturing. */
  bool Printed(const std::string & words) const { return m_Text.str().find(words) != std::string::npos; }

private:
  std::ostringstream m_Text;
  std::streambuf * m_Previous;
};

/** Throws when a MetaImage file holds less pixel data than its header announces (MetaIO only reports it). */
void CheckMetaImageDataComplete(const std::filesystem::path & path, itk::ImageIOBase * io);

} // namespace uraft::detail

#endif

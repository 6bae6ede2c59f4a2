#include "uraftText.h"

#include <cctype>
#include <charconv>
#include <sstream>

namespace uraft::cli
{
namespace
{
bool IsSpace(char c)
{
  return std::isspace(static_cast<unsigned char>(c)) != 0;
}
} // namespace

std::string Trim(std::string_view text)
{
  size_t begin = 0;
  size_t end = text.size();
  while (begin < end && IsSpace(text[begin]))
  {
    ++begin;
  }
  while (end > begin && IsSpace(text[end - 1]))
  {
    --end;
  }
  return std::string(text.substr(begin, end - begin));
}

std::vector<std::string> Split(std::string_view text, char separator)
{
  std::vector<std::string> pieces;
  if (Trim(text).empty())
  {
    return pieces;
  }
  size_t begin = 0;
  while (true)
  {
    const size_t end = text.find(separator, begin);
    pieces.push_back(Trim(text.substr(begin, end == std::string_view::npos ? std::string_view::npos : end - begin)));
    if (end == std::string_view::npos)
    {
      return pieces;
    }
    begin = end + 1;
  }
}

std::string OneLine(std::string_view text)
{
  std::string line;
  bool pendingSpace = false;
  for (const char c : text)
  {
    if (IsSpace(c))
    {
      pendingSpace = !line.empty();
      continue;
    }
    if (pendingSpace)
    {
      line += ' ';
      pendingSpace = false;
    }
    line += c;
  }
  return line;
}

std::string Wrap(std::string_view text, size_t width, std::string_view indent)
{
  std::istringstream words(OneLine(text));
  std::string wrapped;
  std::string line;
  std::string word;
  while (words >> word)
  {
    if (!line.empty() && indent.size() + line.size() + 1 + word.size() > width)
    {
      wrapped.append(indent).append(line).append("\n");
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty())
  {
    wrapped.append(indent).append(line).append("\n");
  }
  return wrapped;
}

std::string ToLower(std::string_view text)
{
  std::string lower(text);
  for (char & c : lower)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return lower;
}

std::string FormatNumber(double value)
{
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

} // namespace uraft::cli

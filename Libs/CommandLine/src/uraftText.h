#ifndef uraftText_h
#define uraftText_h

#include <string>
#include <string_view>
#include <vector>

// Small text helpers shared by the command-line sources (private to the library).
namespace uraft::cli
{

std::string Trim(std::string_view text);
/** Splits at `separator`, trimming each piece; an empty text gives no pieces. */
std::vector<std::string> Split(std::string_view text, char separator);
/** Joins runs of white space (including newlines) into single spaces, and trims. */
std::string OneLine(std::string_view text);
/** Breaks OneLine(text) into lines of at most `width` characters, each prefixed by `indent`. */
std::string Wrap(std::string_view text, size_t width, std::string_view indent);
std::string ToLower(std::string_view text);
/** The shortest decimal text that reads back as `value` ("0.25", "12", "1e-08"). */
std::string FormatNumber(double value);

} // namespace uraft::cli

#endif

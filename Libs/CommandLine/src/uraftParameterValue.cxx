#include "uraftParameterValue.h"

#include "uraftCommandLine.h"
#include "uraftText.h"

#include <charconv>
#include <climits>
#include <cmath>

namespace uraft::cli
{
namespace
{

enum class ValueKind
{
  Integer,
  Real,
  Boolean,
  Text
};

bool StartsWith(std::string_view text, std::string_view prefix)
{
  return text.substr(0, prefix.size()) == prefix;
}

ValueKind KindOf(const ParameterDescription & parameter)
{
  const std::string & tag = parameter.tag;
  if (StartsWith(tag, "integer"))
  {
    return ValueKind::Integer;
  }
  if (StartsWith(tag, "float") || StartsWith(tag, "double") || tag == "point" || tag == "region")
  {
    return ValueKind::Real;
  }
  if (tag == "boolean")
  {
    return ValueKind::Boolean;
  }
  return ValueKind::Text;
}

bool IsPath(const ParameterDescription & parameter)
{
  const std::string & tag = parameter.tag;
  return tag == "image" || tag == "transform" || tag == "file" || tag == "directory" || tag == "table" ||
         tag == "geometry" || tag == "pointfile";
}

// Drops one leading '+', which std::from_chars does not accept.
std::string_view WithoutPlus(std::string_view text)
{
  return (text.size() > 1 && text[0] == '+' && text[1] != '-') ? text.substr(1) : text;
}

void CheckRange(const ParameterDescription & parameter, double number, const std::string & item)
{
  if (parameter.minimum && number < *parameter.minimum)
  {
    throw UsageError(DisplayName(parameter) + " must be at least " + FormatNumber(*parameter.minimum) + ", got " +
                     item);
  }
  if (parameter.maximum && number > *parameter.maximum)
  {
    throw UsageError(DisplayName(parameter) + " must be at most " + FormatNumber(*parameter.maximum) + ", got " +
                     item);
  }
}

std::string CheckEnumeration(const ParameterDescription & parameter, const std::string & value)
{
  const ValueKind kind = KindOf(parameter);
  for (const std::string & element : parameter.elements)
  {
    bool same = element == value;
    if (!same && kind == ValueKind::Integer)
    {
      const auto a = ParseInteger(value);
      same = a && a == ParseInteger(element);
    }
    if (!same && kind == ValueKind::Real)
    {
      const auto a = ParseReal(value);
      same = a && a == ParseReal(element);
    }
    if (same)
    {
      return element;
    }
  }
  std::string choices;
  for (const std::string & element : parameter.elements)
  {
    choices += (choices.empty() ? "" : ", ") + element;
  }
  throw UsageError(DisplayName(parameter) + " must be one of " + choices + "; got '" + value + "'");
}

} // namespace

std::optional<long long> ParseInteger(std::string_view text)
{
  const std::string trimmed = Trim(text);
  const std::string_view digits = WithoutPlus(trimmed);
  long long value = 0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || result.ec != std::errc() || result.ptr != digits.data() + digits.size())
  {
    return std::nullopt;
  }
  return value;
}

std::optional<double> ParseReal(std::string_view text)
{
  const std::string trimmed = Trim(text);
  const std::string_view digits = WithoutPlus(trimmed);
  double value = 0;
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || result.ec != std::errc() || result.ptr != digits.data() + digits.size() ||
      !std::isfinite(value))
  {
    return std::nullopt;
  }
  return value;
}

std::optional<bool> ParseBoolean(std::string_view text)
{
  const std::string lower = ToLower(Trim(text));
  if (lower == "true" || lower == "yes" || lower == "on" || lower == "1")
  {
    return true;
  }
  if (lower == "false" || lower == "no" || lower == "off" || lower == "0")
  {
    return false;
  }
  return std::nullopt;
}

bool IsEnumeration(const ParameterDescription & parameter)
{
  const std::string & tag = parameter.tag;
  return tag.size() > 12 && tag.compare(tag.size() - 12, 12, "-enumeration") == 0;
}

std::string DisplayName(const ParameterDescription & parameter)
{
  if (!parameter.longflag.empty())
  {
    return "--" + parameter.longflag;
  }
  if (!parameter.flag.empty())
  {
    return "-" + parameter.flag;
  }
  if (parameter.index >= 0)
  {
    return "<" + parameter.name + ">";
  }
  return parameter.name;
}

std::string CheckValue(const ParameterDescription & parameter, const std::string & value)
{
  const ValueKind kind = KindOf(parameter);
  if (kind == ValueKind::Boolean)
  {
    const auto flag = ParseBoolean(value);
    if (!flag)
    {
      throw UsageError(DisplayName(parameter) + " expects true or false, got '" + value + "'");
    }
    return *flag ? "true" : "false";
  }
  if (IsEnumeration(parameter))
  {
    return CheckEnumeration(parameter, value);
  }
  if (IsPath(parameter) && Trim(value).empty())
  {
    throw UsageError(DisplayName(parameter) + " expects a path, got an empty value");
  }

  const bool list = parameter.IsVector() || parameter.multiple;
  const std::vector<std::string> items = list ? Split(value, ',') : std::vector<std::string>{ value };
  const std::string expected = kind == ValueKind::Integer ? (list ? "comma-separated integers" : "an integer")
                                                          : (list ? "comma-separated numbers" : "a number");
  for (const std::string & item : items)
  {
    if (kind == ValueKind::Integer)
    {
      const auto number = ParseInteger(item);
      if (!number || *number < INT_MIN || *number > INT_MAX)
      {
        throw UsageError(DisplayName(parameter) + " expects " + expected + ", got '" + value + "'");
      }
      CheckRange(parameter, static_cast<double>(*number), item);
    }
    else if (kind == ValueKind::Real)
    {
      const auto number = ParseReal(item);
      if (!number)
      {
        throw UsageError(DisplayName(parameter) + " expects " + expected + ", got '" + value + "'");
      }
      CheckRange(parameter, *number, item);
    }
  }
  return value;
}

} // namespace uraft::cli

#include "uraftCommandLine.h"

#include "uraftParameterValue.h"
#include "uraftText.h"

#include <limits>

namespace uraft::cli
{
namespace
{

// Reads a value that ParseArguments (or the description's default) has already checked; a value that still
// does not convert comes from a hand-built Arguments and is reported like a bad command line.
template <typename T>
T Converted(const ParameterDescription & parameter, const std::optional<T> & value, const std::string & text)
{
  if (!value)
  {
    throw UsageError(DisplayName(parameter) + " has an invalid value '" + text + "'");
  }
  return *value;
}

} // namespace

Arguments::Arguments(ModuleDescription description, std::map<std::string, std::string> values)
  : m_Description(std::move(description))
  , m_Values(std::move(values))
{}

const ParameterDescription & Arguments::Declared(std::string_view name) const
{
  const ParameterDescription * parameter = m_Description.Find(name);
  if (!parameter)
  {
    throw std::logic_error("the module description declares no parameter '" + std::string(name) + "'");
  }
  return *parameter;
}

void Arguments::Redirect(std::string_view name, std::string value)
{
  m_Values[Declared(name).name] = std::move(value);
}

bool Arguments::WasGiven(std::string_view name) const
{
  Declared(name);
  return m_Values.find(std::string(name)) != m_Values.end();
}

bool Arguments::HasValue(std::string_view name) const
{
  return WasGiven(name) || Declared(name).defaultValue.has_value();
}

std::string Arguments::GetString(std::string_view name) const
{
  const ParameterDescription & parameter = Declared(name);
  if (const auto found = m_Values.find(parameter.name); found != m_Values.end())
  {
    return found->second;
  }
  if (parameter.defaultValue)
  {
    return *parameter.defaultValue;
  }
  throw UsageError("missing required parameter " + DisplayName(parameter));
}

int Arguments::GetInt(std::string_view name) const
{
  const std::string text = GetString(name);
  const auto value = ParseInteger(text);
  const bool fits = value && *value >= std::numeric_limits<int>::min() && *value <= std::numeric_limits<int>::max();
  return static_cast<int>(Converted(Declared(name), fits ? value : std::nullopt, text));
}

double Arguments::GetDouble(std::string_view name) const
{
  const std::string text = GetString(name);
  return Converted(Declared(name), ParseReal(text), text);
}

bool Arguments::GetBool(std::string_view name) const
{
  const std::string text = GetString(name);
  return Converted(Declared(name), ParseBoolean(text), text);
}

std::vector<int> Arguments::GetIntVector(std::string_view name) const
{
  std::vector<int> values;
  for (const std::string & item : GetStringVector(name))
  {
    const auto value = ParseInteger(item);
    const bool fits = value && *value >= std::numeric_limits<int>::min() && *value <= std::numeric_limits<int>::max();
    values.push_back(static_cast<int>(Converted(Declared(name), fits ? value : std::nullopt, item)));
  }
  return values;
}

std::vector<double> Arguments::GetDoubleVector(std::string_view name) const
{
  std::vector<double> values;
  for (const std::string & item : GetStringVector(name))
  {
    values.push_back(Converted(Declared(name), ParseReal(item), item));
  }
  return values;
}

std::vector<std::string> Arguments::GetStringVector(std::string_view name) const
{
  return Split(GetString(name), ',');
}

void Arguments::SetReturnValue(std::string_view name, const std::string & value)
{
  const ParameterDescription & parameter = Declared(name);
  if (!parameter.IsReturnParameter())
  {
    throw std::logic_error("parameter '" + parameter.name +
                           "' is not a return parameter (an output scalar without flag or index)");
  }
  m_ReturnValues[parameter.name] = value;
}

void Arguments::SetReturnValue(std::string_view name, double value)
{
  SetReturnValue(name, FormatNumber(value));
}

} // namespace uraft::cli

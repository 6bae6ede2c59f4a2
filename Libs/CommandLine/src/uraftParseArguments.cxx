#include "uraftCommandLine.h"

#include "uraftParameterValue.h"
#include "uraftText.h"

#include <algorithm>

namespace uraft::cli
{
namespace
{

size_t EditDistance(std::string_view a, std::string_view b)
{
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j)
  {
    row[j] = j;
  }
  for (size_t i = 1; i <= a.size(); ++i)
  {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
    {
      const size_t above = row[j];
      row[j] = std::min({ row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1) });
      diagonal = above;
    }
  }
  return row[b.size()];
}

// Parses one command line against one description; keeps the values collected so far.
class Parser
{
public:
  explicit Parser(const ModuleDescription & description)
    : m_Description(description)
  {
    for (const ParameterDescription * parameter : description.Parameters())
    {
      if (parameter->index >= 0)
      {
        m_Positional.push_back(parameter);
      }
    }
    std::sort(m_Positional.begin(), m_Positional.end(),
              [](const ParameterDescription * a, const ParameterDescription * b) { return a->index < b->index; });
  }

  std::map<std::string, std::string> Parse(const std::vector<std::string> & args)
  {
    bool onlyPositional = false;
    for (size_t i = 0; i < args.size(); ++i)
    {
      const std::string & arg = args[i];
      if (onlyPositional || !LooksLikeFlag(arg))
      {
        AddPositional(arg);
        continue;
      }
      if (arg == "--")
      {
        onlyPositional = true;
        continue;
      }
      const size_t equals = arg.find('=');
      const std::string spelled = arg.substr(0, equals);
      const ParameterDescription & parameter = FindFlag(spelled);
      std::string value;
      if (equals != std::string::npos)
      {
        value = arg.substr(equals + 1);
      }
      else if (parameter.tag == "boolean")
      {
        value = "true"; // a switch never takes the next argument
      }
      else if (i + 1 < args.size() && !LooksLikeFlag(args[i + 1]))
      {
        value = args[++i];
      }
      else
      {
        throw UsageError("missing value for " + spelled);
      }
      Add(parameter, value);
    }
    for (const ParameterDescription * parameter : m_Positional)
    {
      if (m_Values.count(parameter->name) == 0 && !parameter->defaultValue)
      {
        throw UsageError("missing required argument <" + parameter->name + ">");
      }
    }
    return m_Values;
  }

private:
  // "-x" and "--x" are flags; "-", "-3" and "-0.5e2" are values.
  static bool LooksLikeFlag(const std::string & arg)
  {
    return arg.size() > 1 && arg[0] == '-' && !ParseReal(arg);
  }

  const ParameterDescription & FindFlag(const std::string & spelled) const
  {
    const bool isLong = spelled.compare(0, 2, "--") == 0;
    const std::string bare = spelled.substr(isLong ? 2 : 1);
    std::string suggestion;
    size_t bestDistance = 3; // suggest only close spellings
    for (const ParameterDescription * parameter : m_Description.Parameters())
    {
      if ((isLong && parameter->longflag == bare) || (!isLong && parameter->flag == bare))
      {
        return *parameter;
      }
      for (const std::string & candidate : { "--" + parameter->longflag, "-" + parameter->flag })
      {
        // Only a name long enough to be recognisable despite the typo is worth suggesting.
        const size_t nameLength = candidate.size() - (candidate.compare(0, 2, "--") == 0 ? 2 : 1);
        const size_t distance = EditDistance(spelled, candidate);
        if (nameLength > 0 && distance < bestDistance && 3 * distance <= nameLength)
        {
          bestDistance = distance;
          suggestion = candidate;
        }
      }
    }
    throw UsageError("unknown flag " + spelled + (suggestion.empty() ? "" : " (did you mean " + suggestion + "?)"));
  }

  void AddPositional(const std::string & arg)
  {
    if (m_NextPositional >= m_Positional.size())
    {
      throw UsageError("unexpected argument '" + arg + "'");
    }
    const ParameterDescription & parameter = *m_Positional[m_NextPositional];
    Add(parameter, arg);
    // A `multiple` last argument takes every remaining value.
    if (!(parameter.multiple && m_NextPositional + 1 == m_Positional.size()))
    {
      ++m_NextPositional;
    }
  }

  void Add(const ParameterDescription & parameter, const std::string & value)
  {
    const std::string checked = CheckValue(parameter, value);
    const auto found = m_Values.find(parameter.name);
    if (found == m_Values.end())
    {
      m_Values.emplace(parameter.name, checked);
    }
    else if (parameter.multiple)
    {
      found->second += "," + checked;
    }
    else
    {
      throw UsageError(DisplayName(parameter) + " is given more than once");
    }
  }

  const ModuleDescription & m_Description;
  std::vector<const ParameterDescription *> m_Positional;
  size_t m_NextPositional = 0;
  std::map<std::string, std::string> m_Values;
};

} // namespace

Arguments ParseArguments(const ModuleDescription & description, const std::vector<std::string> & args)
{
  return Arguments(description, Parser(description).Parse(args));
}

} // namespace uraft::cli

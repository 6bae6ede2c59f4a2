#include "uraftModuleDescription.h"

#include "uraftParameterValue.h"
#include "uraftText.h"

#include <algorithm>

namespace uraft::cli
{
namespace
{

constexpr size_t LineWidth = 80;
constexpr std::string_view DetailIndent = "        ";

std::string Joined(const std::vector<std::string> & items, std::string_view separator)
{
  std::string text;
  for (const std::string & item : items)
  {
    text += (text.empty() ? "" : std::string(separator)) + item;
  }
  return text;
}

std::string Placeholder(const ParameterDescription & parameter)
{
  if (parameter.tag == "boolean")
  {
    return {};
  }
  if (IsEnumeration(parameter))
  {
    const std::string choices = Joined(parameter.elements, "|");
    return choices.size() <= 40 ? "<" + choices + ">" : "<choice>";
  }
  if (parameter.tag == "point")
  {
    return "<x,y,...>";
  }
  if (parameter.tag == "region")
  {
    return "<cx,cy,cz,rx,ry,rz>";
  }
  if (parameter.IsVector())
  {
    return "<" + parameter.tag.substr(0, parameter.tag.size() - 7) + ",...>";
  }
  return "<" + parameter.tag + ">";
}

std::string Synopsis(const ParameterDescription & parameter)
{
  std::string flags;
  if (!parameter.flag.empty())
  {
    flags = "-" + parameter.flag;
  }
  if (!parameter.longflag.empty())
  {
    flags += (flags.empty() ? "--" : ", --") + parameter.longflag;
  }
  if (parameter.index >= 0)
  {
    flags = "<" + parameter.name + ">";
  }
  else if (const std::string value = Placeholder(parameter); !value.empty())
  {
    flags += " " + value;
  }
  return flags;
}

// The sentences after the description: default, choices, range, file kinds.
std::string Details(const ParameterDescription & parameter)
{
  std::vector<std::string> details;
  if (parameter.index >= 0)
  {
    details.push_back(parameter.defaultValue ? "Optional argument." : "Required argument.");
  }
  if (parameter.IsOutputPath())
  {
    details.push_back("Output.");
  }
  if (parameter.tag == "boolean")
  {
    if (parameter.defaultValue == "true")
    {
      details.push_back("On by default; " + DisplayName(parameter) + "=false turns it off.");
    }
  }
  else if (parameter.defaultValue && !parameter.defaultValue->empty())
  {
    details.push_back("Default: " + *parameter.defaultValue + ".");
  }
  if (IsEnumeration(parameter))
  {
    details.push_back("One of: " + Joined(parameter.elements, ", ") + ".");
  }
  if (parameter.minimum && parameter.maximum)
  {
    details.push_back("Range: " + FormatNumber(*parameter.minimum) + " to " + FormatNumber(*parameter.maximum) +
                      ".");
  }
  else if (parameter.minimum)
  {
    details.push_back("Minimum: " + FormatNumber(*parameter.minimum) + ".");
  }
  else if (parameter.maximum)
  {
    details.push_back("Maximum: " + FormatNumber(*parameter.maximum) + ".");
  }
  if (parameter.multiple)
  {
    details.push_back(parameter.index >= 0 ? "Takes one or more values." : "May be repeated.");
  }
  if (!parameter.fileExtensions.empty())
  {
    details.push_back("File types: " + parameter.fileExtensions + ".");
  }
  return Joined(details, " ");
}

// The description, or the label when there is none, as a sentence.
std::string Explanation(const ParameterDescription & parameter)
{
  std::string text = OneLine(parameter.description.empty() ? parameter.label : parameter.description);
  if (!text.empty() && std::string_view(".!?:").find(text.back()) == std::string_view::npos)
  {
    text += ".";
  }
  return text;
}

std::string DescribeParameter(const ParameterDescription & parameter)
{
  return "  " + Synopsis(parameter) + "\n" +
         Wrap(Explanation(parameter) + " " + Details(parameter), LineWidth, DetailIndent);
}

std::string StandardOptions()
{
  return "Standard options:\n"
         "  -h, --help\n" +
         Wrap("Print this help and exit.", LineWidth, DetailIndent) + "  --xml\n" +
         Wrap("Print the module description (Slicer XML) and exit.", LineWidth, DetailIndent) + "  --version\n" +
         Wrap("Print the module's version and exit.", LineWidth, DetailIndent) + "  --echo\n" +
         Wrap("Print the parsed parameters as name=value lines before running.", LineWidth, DetailIndent) +
         "  --returnparameterfile <file>\n" +
         Wrap("Write the returned values as name = value lines to this file on success.", LineWidth,
              DetailIndent) +
         "  --processinformationaddress <address>\n" +
         Wrap("Accepted for compatibility with Slicer; ignored.", LineWidth, DetailIndent);
}

} // namespace

std::string ModuleDescription::Usage(std::string_view executableName) const
{
  std::string usage = (title.empty() ? std::string(executableName) : title);
  if (!version.empty())
  {
    usage += " (version " + version + ")";
  }
  usage += "\n";
  if (!description.empty())
  {
    usage += Wrap(description, LineWidth, "");
  }

  // Synopsis line: flagged options first, then the positional arguments in order.
  std::vector<const ParameterDescription *> positional;
  std::vector<const ParameterDescription *> returned;
  for (const ParameterDescription * parameter : Parameters())
  {
    if (parameter->index >= 0)
    {
      positional.push_back(parameter);
    }
    if (parameter->IsReturnParameter())
    {
      returned.push_back(parameter);
    }
  }
  std::sort(positional.begin(), positional.end(),
            [](const ParameterDescription * a, const ParameterDescription * b) { return a->index < b->index; });
  usage += "\nUsage: " + std::string(executableName) + " [options]";
  for (const ParameterDescription * parameter : positional)
  {
    const std::string dots = parameter->multiple ? "..." : "";
    usage += parameter->defaultValue ? " [" + parameter->name + dots + "]" : " <" + parameter->name + ">" + dots;
  }
  usage += "\n";

  for (const ParameterGroup & group : groups)
  {
    std::string entries;
    for (const ParameterDescription & parameter : group.parameters)
    {
      if (!parameter.IsReturnParameter())
      {
        entries += DescribeParameter(parameter);
      }
    }
    if (entries.empty())
    {
      continue;
    }
    usage += "\n" + (group.label.empty() ? std::string("Parameters") : group.label);
    usage += group.advanced ? " (advanced):\n" : ":\n";
    if (!group.description.empty())
    {
      usage += Wrap(group.description, LineWidth, "  ");
    }
    usage += entries;
  }

  if (!returned.empty())
  {
    usage += "\nReturned values (written to --returnparameterfile):\n";
    for (const ParameterDescription * parameter : returned)
    {
      usage += "  " + parameter->name + " (" + parameter->tag + ")\n" +
               Wrap(Explanation(*parameter), LineWidth, DetailIndent);
    }
  }

  usage += "\n" + StandardOptions();

  std::string about;
  const auto add = [&about](std::string_view name, const std::string & value) {
    if (!value.empty())
    {
      about += Wrap(std::string(name) + ": " + value, LineWidth, "");
    }
  };
  add("Category", category);
  add("Contributor", contributor);
  add("License", license);
  add("Documentation", documentationUrl);
  add("Acknowledgements", acknowledgements);
  if (!about.empty())
  {
    usage += "\n" + about;
  }
  return usage;
}

} // namespace uraft::cli

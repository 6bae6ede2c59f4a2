#include "uraftModuleDescription.h"

#include "uraftParameterValue.h"
#include "uraftText.h"

#include <pugixml.hpp>

#include <algorithm>
#include <set>
#include <stdexcept>

namespace uraft::cli
{
namespace
{

const std::set<std::string, std::less<>> & ScalarTags()
{
  static const std::set<std::string, std::less<>> tags{ "integer",
                                                        "float",
                                                        "double",
                                                        "boolean",
                                                        "string",
                                                        "point",
                                                        "region",
                                                        "integer-vector",
                                                        "float-vector",
                                                        "double-vector",
                                                        "string-vector",
                                                        "string-enumeration",
                                                        "integer-enumeration",
                                                        "float-enumeration",
                                                        "double-enumeration" };
  return tags;
}

const std::set<std::string, std::less<>> & PathTags()
{
  static const std::set<std::string, std::less<>> tags{ "image",     "transform", "file",     "directory",
                                                        "table",     "geometry",  "pointfile" };
  return tags;
}

// Flags the standard options of RunModule occupy; a module may not redefine them.
bool IsReservedFlag(std::string_view flag)
{
  return flag == "h" || flag == "help" || flag == "xml" || flag == "echo" || flag == "returnparameterfile" ||
         flag == "processinformationaddress";
}

std::string ChildText(const pugi::xml_node & node, const char * child)
{
  return Trim(node.child(child).child_value());
}

std::string StripDashes(std::string text)
{
  text = Trim(text);
  const auto first = text.find_first_not_of('-');
  return first == std::string::npos ? std::string() : text.substr(first);
}

ParameterDescription ParseParameter(const pugi::xml_node & node)
{
  ParameterDescription parameter;
  parameter.tag = node.name();
  parameter.name = ChildText(node, "name");
  if (parameter.name.empty())
  {
    throw std::runtime_error("module description: a <" + parameter.tag + "> parameter has no <name>");
  }
  parameter.label = ChildText(node, "label");
  parameter.description = ChildText(node, "description");
  parameter.flag = StripDashes(ChildText(node, "flag"));
  parameter.longflag = StripDashes(ChildText(node, "longflag"));
  parameter.channel = ChildText(node, "channel");
  if (const pugi::xml_node index = node.child("index"))
  {
    const std::string text = Trim(index.child_value());
    const auto value = ParseInteger(text);
    if (!value || *value < 0)
    {
      throw std::runtime_error("module description: parameter " + parameter.name + " has a bad <index> '" + text +
                               "'");
    }
    parameter.index = static_cast<int>(*value);
  }
  if (const pugi::xml_node value = node.child("default"))
  {
    parameter.defaultValue = Trim(value.child_value());
  }
  if (const pugi::xml_node constraints = node.child("constraints"))
  {
    const auto bound = [&](const char * child) -> std::optional<double> {
      if (!constraints.child(child))
      {
        return std::nullopt;
      }
      const std::string text = ChildText(constraints, child);
      const auto value = ParseReal(text);
      if (!value)
      {
        throw std::runtime_error("module description: parameter " + parameter.name + " has a bad <" + child +
                                 "> '" + text + "'");
      }
      return value;
    };
    parameter.minimum = bound("minimum");
    parameter.maximum = bound("maximum");
    parameter.step = bound("step");
  }
  for (const pugi::xml_node element : node.children("element"))
  {
    parameter.elements.push_back(Trim(element.child_value()));
  }
  parameter.type = node.attribute("type").value();
  parameter.reference = node.attribute("reference").value();
  parameter.fileExtensions = node.attribute("fileExtensions").value();
  const std::string multiple = node.attribute("multiple").value();
  parameter.multiple = multiple == "true" || multiple == "1";
  return parameter;
}

void CheckParameter(const ParameterDescription & parameter)
{
  const std::string where = "module description: parameter " + parameter.name;
  if (!parameter.channel.empty() && parameter.channel != "input" && parameter.channel != "output")
  {
    throw std::runtime_error(where + " has channel '" + parameter.channel + "' (expected input or output)");
  }
  if (parameter.flag.empty() && parameter.longflag.empty() && parameter.index < 0 &&
      !parameter.IsReturnParameter())
  {
    throw std::runtime_error(where + " has neither <flag>, <longflag> nor <index>");
  }
  if (parameter.index >= 0 && (!parameter.flag.empty() || !parameter.longflag.empty()))
  {
    throw std::runtime_error(where + " has both an <index> and a flag");
  }
  if (IsReservedFlag(parameter.flag) || IsReservedFlag(parameter.longflag))
  {
    throw std::runtime_error(where + " uses a flag reserved for the standard options");
  }
  if (IsEnumeration(parameter) && parameter.elements.empty())
  {
    throw std::runtime_error(where + " is an enumeration without <element>");
  }
  if (parameter.defaultValue)
  {
    try
    {
      CheckValue(parameter, *parameter.defaultValue);
    }
    catch (const std::exception & error)
    {
      throw std::runtime_error(where + " has an invalid <default>: " + error.what());
    }
  }
}

// Names, flags and indices must be unique, and indices must be 0, 1, 2, ... so positions are unambiguous.
void CheckUnique(const std::vector<const ParameterDescription *> & parameters)
{
  std::set<std::string> names;
  std::set<std::string> flags;
  std::vector<int> indices;
  for (const ParameterDescription * parameter : parameters)
  {
    if (!names.insert(parameter->name).second)
    {
      throw std::runtime_error("module description: parameter name " + parameter->name + " is used twice");
    }
    for (const std::string & flag : { "-" + parameter->flag, "--" + parameter->longflag })
    {
      if (flag != "-" && flag != "--" && !flags.insert(flag).second)
      {
        throw std::runtime_error("module description: flag " + flag + " is used twice");
      }
    }
    if (parameter->index >= 0)
    {
      indices.push_back(parameter->index);
    }
  }
  std::sort(indices.begin(), indices.end());
  for (size_t i = 0; i < indices.size(); ++i)
  {
    if (indices[i] != static_cast<int>(i))
    {
      throw std::runtime_error("module description: parameter indices must be 0, 1, 2, ... without gaps");
    }
  }
}

} // namespace

bool ParameterDescription::IsReturnParameter() const
{
  return channel == "output" && flag.empty() && longflag.empty() && index < 0 && ScalarTags().count(tag) > 0;
}

bool ParameterDescription::IsOutputPath() const
{
  return channel == "output" && PathTags().count(tag) > 0;
}

bool ParameterDescription::IsVector() const
{
  return tag == "point" || tag == "region" ||
         (tag.size() > 7 && tag.compare(tag.size() - 7, 7, "-vector") == 0);
}

ModuleDescription ModuleDescription::Parse(std::string_view xml)
{
  pugi::xml_document document;
  const pugi::xml_parse_result result = document.load_buffer(xml.data(), xml.size());
  if (!result)
  {
    throw std::runtime_error(std::string("module description: malformed XML (") + result.description() +
                             " at offset " + std::to_string(result.offset) + ")");
  }
  const pugi::xml_node executable = document.child("executable");
  if (!executable)
  {
    throw std::runtime_error("module description: the root element must be <executable>");
  }

  ModuleDescription module;
  module.category = ChildText(executable, "category");
  module.title = ChildText(executable, "title");
  module.description = ChildText(executable, "description");
  module.version = ChildText(executable, "version");
  module.documentationUrl = ChildText(executable, "documentation-url");
  module.license = ChildText(executable, "license");
  module.contributor = ChildText(executable, "contributor");
  module.acknowledgements = ChildText(executable, "acknowledgements");

  for (const pugi::xml_node groupNode : executable.children("parameters"))
  {
    ParameterGroup group;
    group.label = ChildText(groupNode, "label");
    group.description = ChildText(groupNode, "description");
    const std::string advanced = groupNode.attribute("advanced").value();
    group.advanced = advanced == "true" || advanced == "1";
    for (const pugi::xml_node node : groupNode.children())
    {
      const std::string tag = node.name();
      if (node.type() != pugi::node_element || tag == "label" || tag == "description")
      {
        continue;
      }
      if (ScalarTags().count(tag) == 0 && PathTags().count(tag) == 0)
      {
        throw std::runtime_error("module description: unknown parameter kind <" + tag + ">");
      }
      ParameterDescription parameter = ParseParameter(node);
      // A switch that is not given is off.
      if (parameter.tag == "boolean" && !parameter.defaultValue && !parameter.IsReturnParameter())
      {
        parameter.defaultValue = "false";
      }
      CheckParameter(parameter);
      group.parameters.push_back(std::move(parameter));
    }
    module.groups.push_back(std::move(group));
  }
  CheckUnique(module.Parameters());
  return module;
}

const ParameterDescription * ModuleDescription::Find(std::string_view name) const
{
  for (const ParameterGroup & group : groups)
  {
    for (const ParameterDescription & parameter : group.parameters)
    {
      if (parameter.name == name)
      {
        return &parameter;
      }
    }
  }
  return nullptr;
}

std::vector<const ParameterDescription *> ModuleDescription::Parameters() const
{
  std::vector<const ParameterDescription *> parameters;
  for (const ParameterGroup & group : groups)
  {
    for (const ParameterDescription & parameter : group.parameters)
    {
      parameters.push_back(&parameter);
    }
  }
  return parameters;
}

} // namespace uraft::cli

#ifndef uraftModuleDescription_h
#define uraftModuleDescription_h

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace uraft::cli
{

/** One typed parameter of a Slicer ModuleDescription (`<integer>`, `<image>`, `<string-enumeration>`, ...). */
struct ParameterDescription
{
  std::string tag;         ///< element name: integer, float, double, boolean, string, image, transform, file,
                           ///< directory, table, point, integer-vector, float-vector, double-vector,
                           ///< string-vector, string-enumeration, integer-enumeration, ...
  std::string name;        ///< identifier used by the module's code and in return-parameter files
  std::string label;
  std::string description;
  std::string flag;        ///< short flag without the dash, empty if none
  std::string longflag;    ///< long flag without the dashes, empty if none
  int index = -1;          ///< position for index parameters, -1 for flagged ones
  std::string channel;     ///< "input", "output" or empty
  std::optional<std::string> defaultValue;
  std::optional<double> minimum; ///< from <constraints>
  std::optional<double> maximum;
  std::optional<double> step;
  std::vector<std::string> elements; ///< allowed values of enumerations
  std::string type;        ///< the `type` attribute (image: scalar/vector/label..., transform: linear/nonlinear...)
  std::string reference;   ///< the `reference` attribute (transforms)
  std::string fileExtensions; ///< the `fileExtensions` attribute
  bool multiple = false;   ///< the `multiple` attribute

  /** Output scalars without flag or index are return parameters (written to --returnparameterfile). */
  bool IsReturnParameter() const;
  /** A file-like parameter (image, transform, file, table, directory) on the output channel. */
  bool IsOutputPath() const;
  bool IsVector() const; ///< *-vector, point and region (comma-separated values)
};

struct ParameterGroup
{
  std::string label;
  std::string description;
  bool advanced = false;
  std::vector<ParameterDescription> parameters;
};

/** A module's XML description as Slicer defines it; the single source of truth for its command line. */
struct ModuleDescription
{
  std::string category;
  std::string title;
  std::string description;
  std::string version;
  std::string documentationUrl;
  std::string license;
  std::string contributor;
  std::string acknowledgements;
  std::vector<ParameterGroup> groups;

  /** Parses the XML text; throws std::runtime_error naming the problem (malformed XML, missing name, ...). */
  static ModuleDescription Parse(std::string_view xml);

  /** The parameter called `name`, or nullptr. */
  const ParameterDescription * Find(std::string_view name) const;
  /** All parameters in document order. */
  std::vector<const ParameterDescription *> Parameters() const;
  /** The text printed by --help, derived from the description. */
  std::string Usage(std::string_view executableName) const;
};

} // namespace uraft::cli

#endif

#ifndef uraftModuleBlockExpectations_h
#define uraftModuleBlockExpectations_h

// What the tests of the modules' shared parameter blocks check (test-only).

#include "uraftModuleDescription.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace uraft::cli
{

/** A module's XML description, read from the source tree. */
inline ModuleDescription DescriptionOf(const std::string & relativePath)
{
  std::ifstream file(std::string(URAFT_SOURCE_DIR) + "/" + relativePath);
  std::ostringstream xml;
  xml << file.rdbuf();
  return ModuleDescription::Parse(xml.str());
}

/** Expects every module to declare each of `names` as the first module does: tag, flag, enumeration, constraints
 *  and, unless ownDefault(module, name), default. */
template <typename Names>
void ExpectSameBlock(const std::vector<std::string> & modules, const Names & names,
                     const std::function<bool(const std::string &, std::string_view)> & ownDefault = {})
{
  const ModuleDescription reference = DescriptionOf(modules.front());
  for (const std::string & module : modules)
  {
    const ModuleDescription description = DescriptionOf(module);
    for (const std::string_view name : names)
    {
      const ParameterDescription * parameter = description.Find(name);
      ASSERT_NE(parameter, nullptr) << module << " does not declare " << name;
      const ParameterDescription * expected = reference.Find(name);
      ASSERT_NE(expected, nullptr) << modules.front() << " does not declare " << name;
      EXPECT_EQ(parameter->tag, expected->tag) << module << ": " << name;
      EXPECT_EQ(parameter->longflag, expected->longflag) << module << ": " << name;
      EXPECT_EQ(parameter->elements, expected->elements) << module << ": " << name;
      EXPECT_EQ(parameter->minimum, expected->minimum) << module << ": " << name;
      EXPECT_EQ(parameter->maximum, expected->maximum) << module << ": " << name;
      if (!ownDefault || !ownDefault(module, name))
      {
        EXPECT_EQ(parameter->defaultValue, expected->defaultValue) << module << ": " << name;
      }
    }
  }
}

} // namespace uraft::cli

#endif

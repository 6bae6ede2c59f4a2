#ifndef uraftScopedTemporaryFolder_h
#define uraftScopedTemporaryFolder_h

#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

/** A fresh folder under the system temporary folder, removed at the end of the test. */
class ScopedTemporaryFolder
{
public:
  explicit ScopedTemporaryFolder(const std::string & name)
    : m_Path(std::filesystem::temp_directory_path() /
             ("uraft-cli-" + name + "-" + std::to_string(::getpid())))
  {
    std::filesystem::remove_all(m_Path);
    std::filesystem::create_directories(m_Path);
  }
  ~ScopedTemporaryFolder()
  {
    std::error_code ignored;
    std::filesystem::remove_all(m_Path, ignored);
  }
  const std::filesystem::path & Path() const { return m_Path; }

private:
  std::filesystem::path m_Path;
};

#endif

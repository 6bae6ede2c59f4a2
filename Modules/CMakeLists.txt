add_subdirectory(CLI)

// Scratch paths for the report tests: under the system's temporary folder, with the process id in
// the name, so that test processes of two build folders running at once never share a file.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace test_fixture {

inline std::filesystem::path scratch_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("dssdem_test_" + std::to_string(static_cast<long>(getpid())) + "_" + name);
}

}  // namespace test_fixture

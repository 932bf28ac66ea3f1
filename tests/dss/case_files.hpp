// Case files written for a test, and the message read_case refuses one with: shared by the DSS
// case-file tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/process_temp_dir.hpp"
#include "io/input_error.hpp"
#include "results/case_config.hpp"

namespace case_files {

// Writes `text` as `name` in this test process's own folder; returns its path.
inline std::string write_case(const std::string& name, const std::string& text) {
  const std::string dir = process_temp_dir() + "/dss_case_files";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The message of the InputError read_case throws for `text` ("" when it does not throw).
inline std::string error_of(const std::string& text) {
  try {
    results::read_case(write_case("bad.toml", text));
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace case_files

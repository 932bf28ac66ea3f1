// A temporary folder of this test process's own, under gtest's TempDir() (TEST_TMPDIR when the
// test presets run the suite): several builds' suites may run at once on one machine, and fixed
// names under a shared temporary folder would collide.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

inline std::string process_temp_dir() {
  const std::string dir = testing::TempDir() + "/dssdem-test-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

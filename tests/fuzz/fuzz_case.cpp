// libFuzzer target: the case parser (see fuzz_targets.hpp).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::parse_case(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}

// The seeds of `dssdem sweep --seeds`: a count N (seeds 1..N), a range A-B, or a list A,B,C.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace study {

// Throws io::InputError naming the option and what was expected; seeds are >= 0 and distinct.
std::vector<std::int64_t> parse_seeds(const std::string& text);

}  // namespace study

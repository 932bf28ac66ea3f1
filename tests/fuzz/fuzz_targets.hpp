// The parsers a user's file goes through, as one function per kind of input: the fuzz targets
// (libFuzzer) and the replay test of the fuzz regressions both call these. Every defect of an
// input must come out as io::InputError; anything else escaping (another exception, a crash, a
// sanitizer report) is a bug.
#pragma once

#include <sstream>
#include <string>

#include "io/ball_csv.hpp"
#include "io/input_error.hpp"
#include "io/scene_config.hpp"
#include "results/case_config.hpp"

namespace fuzz {

// Returns true when the input was accepted, false when it was refused with an InputError.
inline bool parse_case(const std::string& text) {
  try {
    const dss::CaseSpec spec = results::read_case_text(text, "fuzz.toml");
    // An accepted case writes its resolved form, which must read back.
    results::read_case_text(results::case_to_toml(spec), "resolved.toml");
    return true;
  } catch (const io::InputError&) {
    return false;
  }
}

inline bool parse_scene(const std::string& text) {
  try {
    io::read_scene_text(text, "fuzz/scene.toml");
    return true;
  } catch (const io::InputError&) {
    return false;
  }
}

inline bool parse_balls(const std::string& text) {
  try {
    std::istringstream in(text);
    io::read_ball_csv(in, "balls.csv");
    return true;
  } catch (const io::InputError&) {
    return false;
  }
}

}  // namespace fuzz

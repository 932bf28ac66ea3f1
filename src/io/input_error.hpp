// InputError: bad input (case, scene or data file). Its message names the file, the line where
// known, the key, what was found and what was expected; the command line turns it into exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace io {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace io

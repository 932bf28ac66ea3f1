// Results folders: never overwrite one by accident.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace io {

// A results file that cannot be written while a run goes (disk full, folder made read-only): the
// message names the file and the system's reason; the run stops with exit code 3, keeping what
// was written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Creates `dir` if needed (a folder that cannot be made is bad input: InputError). An existing
// non-empty folder is refused (InputError) unless `force`.
void prepare_output_dir(const std::string& dir, bool force);

// Opens a file for writing or throws OutputError naming it and the system's reason.
struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
std::FILE* open_for_writing(const std::string& path, const char* mode = "w");
// Flushes `f` and throws OutputError naming `path` if the write failed (a full disk shows here).
void check_written(std::FILE* f, const std::string& path);

// Writes text to path via a temporary file and a rename, so a reader never sees half a file.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace io

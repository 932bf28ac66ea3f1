// Results folders: never overwrite one by accident.
#pragma once

#include <string>

namespace io {

// Creates `dir` if needed. An existing non-empty folder is refused (InputError) unless `force`.
void prepare_output_dir(const std::string& dir, bool force);

// Opens a file for writing or throws std::runtime_error naming it and the system's reason.
struct FileCloser { void operator()(std::FILE* f) const { if (f) std::fclose(f); } };
std::FILE* open_for_writing(const std::string& path, const char* mode = "w");

}  // namespace io

#include "io/output_dir.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "io/input_error.hpp"

namespace io {

void check_written(std::FILE* f, const std::string& path) {
  if (std::fflush(f) != 0 || std::ferror(f)) {
    throw OutputError(fmt::format("{}: write failed: {}", path, std::strerror(errno)));
  }
}

void prepare_output_dir(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) {
      throw InputError(
          fmt::format("{}: exists and is not a folder, expected a results folder", dir));
    }
    if (!fs::is_empty(dir, ec) && !force) {
      throw InputError(fmt::format(
          "{}: the results folder exists and is not empty; choose another --out or pass --force "
          "to write over it",
          dir));
    }
  }
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(
        fmt::format("{}: cannot create the results folder: {}; expected a folder that "
                    "can be written (choose another --out)",
                    dir, ec.message()));
  }
}

std::FILE* open_for_writing(const std::string& path, const char* mode) {
  std::FILE* f = std::fopen(path.c_str(), mode);
  if (!f) throw OutputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
  return f;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::unique_ptr<std::FILE, FileCloser> f(open_for_writing(tmp));
    std::fputs(text.c_str(), f.get());
    check_written(f.get(), tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw OutputError(fmt::format("{}: cannot rename into place: {}", path, ec.message()));
}

}  // namespace io

// Checkpoint files: the header and checksum, the temporary file, flush to disk and rename, the
// choice of the newest valid one.
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/binary_io.hpp"
#include "io/input_error.hpp"
#include "io/output_dir.hpp"
#include "results/checkpoint.hpp"

namespace results {

namespace {
namespace fs = std::filesystem;

constexpr char kMagic[8] = {'D', 'S', 'S', 'D', 'E', 'M', 'C', 'K'};
constexpr std::uint32_t kByteOrder = 0x01020304;  // reads back otherwise on another byte order

struct Header {
  char magic[8];
  std::uint32_t format;
  std::uint32_t byte_order;
  std::uint32_t double_size;
  std::uint32_t crc;
  std::uint64_t payload_size;
};
static_assert(sizeof(Header) == 32);

std::string file_name(std::int64_t step) {
  return fmt::format("step-{:012d}.ckpt", step);
}

// The checkpoint files of DIR, newest (largest step) first.
std::vector<fs::path> checkpoint_files(const std::string& run_dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(checkpoint_dir(run_dir), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step-", 0) == 0 && e.path().extension() == ".ckpt") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) { return a > b; });
  return files;
}

// Flushes a file's data to the disk (not just to the kernel), so that a power cut after the
// rename cannot leave a renamed but empty file.
void sync_file(std::FILE* f, const std::string& path) {
  if (std::fflush(f) != 0 || std::ferror(f) || ::fsync(::fileno(f)) != 0) {
    throw io::OutputError(
        fmt::format("{}: cannot write the checkpoint: {}", path, std::strerror(errno)));
  }
}

void sync_dir(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);  // best effort: the rename is already atomic; this makes it durable
    ::close(fd);
  }
}
}  // namespace

std::string checkpoint_dir(const std::string& run_dir) {
  return run_dir + "/checkpoint";
}

bool has_checkpoint(const std::string& run_dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(checkpoint_dir(run_dir), ec)) {
    if (e.path().extension() == ".ckpt") return true;
  }
  return false;
}

std::string write_checkpoint(const std::string& run_dir, std::int64_t step,
                             const std::vector<char>& payload) {
  const std::string dir = checkpoint_dir(run_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io::OutputError(fmt::format("{}: cannot create the folder: {}", dir, ec.message()));
  const std::string path = dir + "/" + file_name(step);
  const std::string tmp = path + ".tmp";
  Header h{};
  std::memcpy(h.magic, kMagic, sizeof kMagic);
  h.format = kCheckpointFormat;
  h.byte_order = kByteOrder;
  h.double_size = sizeof(double);
  h.crc = io::crc32(payload.data(), payload.size());
  h.payload_size = payload.size();
  {
    std::unique_ptr<std::FILE, io::FileCloser> f(io::open_for_writing(tmp, "wb"));
    if (std::fwrite(&h, sizeof h, 1, f.get()) != 1 ||
        std::fwrite(payload.data(), 1, payload.size(), f.get()) != payload.size()) {
      const int err = errno;
      f.reset();
      fs::remove(tmp, ec);
      throw io::OutputError(
          fmt::format("{}: cannot write the checkpoint: {}", tmp, std::strerror(err)));
    }
    sync_file(f.get(), tmp);
  }
  fs::rename(tmp, path, ec);
  if (ec)
    throw io::OutputError(
        fmt::format("{}: cannot rename the checkpoint into place: {}", path, ec.message()));
  sync_dir(dir);
  // Keep the newest few; older ones (and temporary files a crash left) go.
  const std::vector<fs::path> files = checkpoint_files(run_dir);
  for (std::size_t k = kKeptCheckpoints; k < files.size(); ++k) fs::remove(files[k], ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".tmp" && e.path() != fs::path(tmp)) fs::remove(e.path(), ec);
  }
  return path;
}

std::vector<char> read_checkpoint_payload(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::CorruptData("cannot be opened");
  Header h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h))
    throw io::CorruptData("shorter than its header");
  if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
    throw io::CorruptData("not a dssdem checkpoint");
  if (h.byte_order != kByteOrder || h.double_size != sizeof(double)) {
    throw io::CorruptData("written on a machine of another byte order or number size");
  }
  if (h.format != kCheckpointFormat) {
    throw io::CorruptData(
        fmt::format("format {}, this dssdem reads format {}", h.format, kCheckpointFormat));
  }
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec || size != sizeof h + h.payload_size) {
    throw io::CorruptData(
        fmt::format("{} bytes, its header says {} (truncated?)", size, sizeof h + h.payload_size));
  }
  std::vector<char> payload(h.payload_size);
  if (!in.read(payload.data(), static_cast<std::streamsize>(payload.size())))
    throw io::CorruptData("truncated");
  if (io::crc32(payload.data(), payload.size()) != h.crc)
    throw io::CorruptData("checksum mismatch (damaged)");
  return payload;
}

Checkpoint read_newest_checkpoint(const std::string& run_dir, std::string& path,
                                  std::vector<std::string>& skipped) {
  const std::vector<fs::path> files = checkpoint_files(run_dir);
  for (const fs::path& f : files) {
    try {
      Checkpoint c = decode_checkpoint(read_checkpoint_payload(f.string()));
      path = f.string();
      return c;
    } catch (const io::CorruptData& e) {
      skipped.push_back(fmt::format("{}: {}", f.string(), e.what()));
    }
  }
  std::string detail =
      files.empty() ? "there is none" : fmt::format("none of its {} files is valid", files.size());
  for (const std::string& s : skipped) detail += "; " + s;
  throw io::InputError(
      fmt::format("{}: no checkpoint to resume from ({}); expected the folder of a "
                  "`dssdem run` that wrote one",
                  checkpoint_dir(run_dir), detail));
}

void remove_checkpoints(const std::string& run_dir) {
  std::error_code ec;
  fs::remove_all(checkpoint_dir(run_dir), ec);
}

}  // namespace results

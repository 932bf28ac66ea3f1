// The .pvd series file of the VTK snapshots: ParaView's index of them by time, rewritten whole
// after each snapshot so that it is valid at any stop, and read back on resume.
#include <fmt/format.h>

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <regex>
#include <stdexcept>
#include <string>

#include "io/output_dir.hpp"
#include "io/vtk_writer.hpp"

namespace io {

PvdSeries::PvdSeries(std::string pvd_path) : path_(std::move(pvd_path)) {}

void PvdSeries::add(double time_s, const std::string& relative_file, int part) {
  entries_.push_back({time_s, part, relative_file});
}

void PvdSeries::add_snapshot(double time_s, const std::string& stem) {
  add(time_s, stem + "_balls.vtp", 0);
  add(time_s, stem + "_contacts.vtp", 1);
  add(time_s, stem + "_walls.vtp", 2);
}

std::size_t PvdSeries::load_existing() {
  std::ifstream in(path_);
  if (!in) return 0;
  // Only this class's own format is read back: one DataSet element per line.
  const std::regex entry(
      R"re(<DataSet timestep="([^"]*)" group="[^"]*" part="(-?\d+)" file="([^"]*)"/>)re");
  auto unescape = [](std::string s) {
    const std::pair<const char*, const char*> codes[] = {
        {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}};
    for (const auto& [code, text] : codes) {
      for (std::size_t p = s.find(code); p != std::string::npos; p = s.find(code, p + 1)) {
        s.replace(p, std::strlen(code), text);
      }
    }
    return s;
  };
  std::size_t n = 0;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_search(line, m, entry)) continue;
    entries_.push_back({std::stod(m[1]), std::stoi(m[2]), unescape(m[3])});
    ++n;
  }
  return n;
}

namespace {
std::string xml_attribute(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}
}  // namespace

void PvdSeries::write() const {
  // Written to a temporary name and renamed, so a reader never sees half a file.
  const std::string tmp = path_ + ".tmp";
  {
    std::unique_ptr<std::FILE, FileCloser> f(open_for_writing(tmp));
    fmt::print(f.get(), "<?xml version=\"1.0\"?>\n");
    fmt::print(f.get(), "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"{}\">\n",
               std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
    fmt::print(f.get(), "  <Collection>\n");
    for (const Entry& e : entries_) {
      fmt::print(f.get(),
                 "    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                 e.time_s, e.part, xml_attribute(e.file));
    }
    fmt::print(f.get(), "  </Collection>\n</VTKFile>\n");
    if (std::ferror(f.get()) || std::fclose(f.release()) != 0) {
      throw std::runtime_error(tmp + ": write failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error(
        fmt::format("{}: cannot rename to {}: {}", tmp, path_, std::strerror(errno)));
  }
}

}  // namespace io

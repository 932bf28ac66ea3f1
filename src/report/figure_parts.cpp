#include "report/figure_parts.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

namespace report::figure_parts {

namespace {
constexpr const char* kRunColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                       "#E69F00", "#56B4E9", "#000000", "#999999"};
}  // namespace

const char* run_colour(std::size_t k) {
  return kRunColours[k % std::size(kRunColours)];
}

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool keep =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
    out += keep ? c : '_';
  }
  return out.empty() ? "run" : out;
}

std::string fmt_value(double v) {
  return std::isfinite(v) ? fmt::format("{:.8g}", v) : "NaN";
}

std::string terminal_block(const PlotJob& job) {
  std::string s;
  // pngcairo draws antialiased lines and UTF-8 text; Debian's gnuplot-nox has it, but the libgd
  // png terminal is taken where a build lacks cairo.
  s += fmt::format("set terminal @png_terminal size {},{} enhanced font 'Sans,12'\n", job.width,
                   job.height);
  s += fmt::format("set output '../{}.png'\n", job.base);
  s += job.body;
  s += "unset output\n";
  s += fmt::format("set terminal svg size {},{} enhanced font 'Sans,12' background '#ffffff'\n",
                   job.width, job.height);
  s += fmt::format("set output '../{}.svg'\n", job.base);
  s += job.body;
  s += "unset output\n\n";
  return s;
}

// The common frame of a curve-vs-strain figure, as in the paper's Figs. 5-8.
std::string strain_axes(const std::string& ylabel) {
  return "reset\nset encoding utf8\nset datafile missing 'NaN'\n"
         "set xlabel \"Shear strain, γ_{xz} (%)\"\n"
         "set ylabel \"" +
         ylabel +
         "\"\n"
         "set grid lc rgb '#dddddd'\n"
         // Below the axes, the legend never hides a curve, whatever shape the curves take.
         "set key outside below center horizontal box lc rgb '#bbbbbb' samplen 3 spacing 1.1\n"
         "set xrange [0:*]\nset autoscale xfixmax\nset mxtics 2\nset mytics 2\n";
}

}  // namespace report::figure_parts

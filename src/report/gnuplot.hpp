// Running gnuplot (Debian's gnuplot-nox) on a generated script: the report draws every figure
// with it, so the curves, axes and fonts are a well-kept plotter's, and the script and data stay
// beside the figures for anyone who wants to restyle them.
#pragma once

#include <stdexcept>
#include <string>

namespace report {

// gnuplot is missing or a script failed; the message says which and what to do.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs `gnuplot SCRIPT` with `work_dir` as the current folder (the script names its files
// relative to it). Throws PlotError with gnuplot's own messages when it fails.
void run_gnuplot(const std::string& work_dir, const std::string& script_name);

// `text` as a gnuplot single-quoted string (no escapes are processed inside; a quote doubles).
std::string gnuplot_quote(const std::string& text);

}  // namespace report

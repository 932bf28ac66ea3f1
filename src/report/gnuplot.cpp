#include "report/gnuplot.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace report {

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "''";
    else if (c != '\n' && c != '\r')
      out += c;
  }
  return out + "'";
}

void run_gnuplot(const std::string& work_dir, const std::string& script_name) {
  const std::string log_path = work_dir + "/gnuplot.log";
  // fork + exec rather than system(): no shell, so no quoting of paths, and the child's folder
  // is set without touching ours.
  const pid_t pid = fork();
  if (pid < 0) throw PlotError(fmt::format("cannot start gnuplot: {}", std::strerror(errno)));
  if (pid == 0) {
    if (chdir(work_dir.c_str()) != 0) _exit(126);
    const int log = open("gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) {
      dup2(log, STDOUT_FILENO);
      dup2(log, STDERR_FILENO);
      close(log);
    }
    execlp("gnuplot", "gnuplot", script_name.c_str(), static_cast<char*>(nullptr));
    _exit(127);  // exec failed: the shell's code for "command not found"
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw PlotError(fmt::format("waiting for gnuplot: {}", std::strerror(errno)));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    throw PlotError(
        "gnuplot was not found on PATH: the report draws its figures with it; "
        "install Debian's gnuplot-nox (tools/bootstrap does)");
  }
  std::ifstream log(log_path);
  std::stringstream text;
  text << log.rdbuf();
  throw PlotError(fmt::format("gnuplot failed on {}/{} (status {}):\n{}", work_dir, script_name,
                              WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()));
}

}  // namespace report

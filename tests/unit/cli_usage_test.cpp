// The dssdem binary's answers to a missing verb and to bad option values: `dssdem` alone lists
// every verb with an example of its use, and a numeric option out of range is worded as the
// program's other messages ("--threads: found 0, expected at least 1"); both exit with code 2.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scratch_files.hpp"

namespace {

struct Result {
  int code;
  std::string out, err;
};

Result run_dssdem(const std::string& args) {
  test_files::ScratchDir dir("dssdem-cli-usage");
  const std::string out = dir / "stdout", err = dir / "stderr";
  const int code =
      test_files::run_command(std::string(DSSDEM_BINARY) + " " + args + " > " +
                              test_files::quoted(out) + " 2> " + test_files::quoted(err));
  return {code, test_files::read_text(out), test_files::read_text(err)};
}

TEST(CliUsage, NoVerbListsEveryVerbWithAnExample) {
  const Result r = run_dssdem("");
  EXPECT_EQ(r.code, 2);
  const std::vector<std::string> verbs = {"scene",  "bench", "report",    "run",         "check",
                                          "resume", "sweep", "calibrate", "lab-from-run"};
  for (const std::string& verb : verbs) {
    // The verb's line, then on the next line its example: a whole command line of that verb.
    const std::size_t listed = r.err.find("\n  " + verb + " ");
    ASSERT_NE(listed, std::string::npos) << verb << " is not listed:\n" << r.err;
    const std::size_t next = r.err.find('\n', listed + 1) + 1;
    const std::string example = r.err.substr(next, r.err.find('\n', next) - next);
    EXPECT_NE(example.find("e.g. dssdem " + verb + " "), std::string::npos)
        << verb << " has no example on the line after it:\n"
        << r.err;
  }
}

TEST(CliUsage, ThreadsBelowOneIsWordedAsOtherBadInput) {
  const Result r = run_dssdem("run case.toml --threads 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--threads: found 0, expected at least 1"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("not in range"), std::string::npos) << r.err;
}

TEST(CliUsage, NotANumberAndOutOfRangeSayWhatWasExpected) {
  const Result threads = run_dssdem("run case.toml --threads two");
  EXPECT_EQ(threads.code, 2);
  EXPECT_NE(threads.err.find("--threads: found two, expected an integer, at least 1"),
            std::string::npos)
      << threads.err;
  const Result sizes = run_dssdem("bench --sizes 3");
  EXPECT_EQ(sizes.code, 2);
  EXPECT_NE(sizes.err.find("--sizes: found 3, expected an integer in [10, 100000000]"),
            std::string::npos)
      << sizes.err;
  const Result every = run_dssdem("run case.toml --checkpoint-every -1");
  EXPECT_EQ(every.code, 2);
  EXPECT_NE(every.err.find("--checkpoint-every: found -1, expected a number >= 0"),
            std::string::npos)
      << every.err;
}

}  // namespace

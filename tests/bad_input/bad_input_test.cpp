// The bad-input corpus: every file under tests/bad_input/ is one class of error, with the
// substrings its one-line message must hold (file, line where TOML gives it, key, what was found,
// what was expected) in a sidecar: case/NAME.toml with case/NAME.expected, and
// scene/NAME/scene.toml (with its balls.csv) with scene/NAME/expected. Each is run through the
// dssdem binary as a user would; it must exit with code 2, print exactly one message line on
// stderr that holds every expected substring (a TOML syntax error adds the offending line and a
// caret under its column, "  4 | [specimen" and "    |          ^", which the expected substrings
// may hold too), and write nothing (no results folder, no file in the folder it ran in).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const std::string kCorpus = std::string(DSSDEM_SOURCE_DIR) + "/tests/bad_input";

struct BadInput {
  std::string name;                  // for the test's name
  std::string input;                 // the case or scene file
  std::string verb;                  // check, run or scene
  std::vector<std::string> message;  // substrings the message must hold
};
void PrintTo(const BadInput& b, std::ostream* os) {
  *os << b.name;
}

BadInput read_expected(const std::string& name, const std::string& input, const fs::path& sidecar) {
  BadInput b{name, input, "", {}};
  std::ifstream in(sidecar);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("verb: ", 0) == 0) b.verb = line.substr(6);
    if (line.rfind("message: ", 0) == 0) b.message.push_back(line.substr(9));
  }
  return b;
}

std::vector<BadInput> corpus() {
  std::vector<BadInput> out;
  for (const auto& e : fs::directory_iterator(kCorpus + "/case")) {
    if (e.path().extension() != ".expected") continue;
    const std::string stem = e.path().stem().string();
    out.push_back(read_expected("case_" + stem,
                                (e.path().parent_path() / (stem + ".toml")).string(), e.path()));
  }
  for (const auto& e : fs::directory_iterator(kCorpus + "/scene")) {
    if (!e.is_directory()) continue;
    const std::string stem = e.path().filename().string();
    out.push_back(
        read_expected("scene_" + stem, (e.path() / "scene.toml").string(), e.path() / "expected"));
  }
  std::sort(out.begin(), out.end(),
            [](const BadInput& a, const BadInput& b) { return a.name < b.name; });
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class BadInputCorpus : public testing::TestWithParam<BadInput> {};

TEST_P(BadInputCorpus, ExitsTwoWithOneMessageAndWritesNothing) {
  const BadInput& b = GetParam();
  ASSERT_TRUE(b.verb == "check" || b.verb == "run" || b.verb == "scene") << "sidecar of " << b.name;
  ASSERT_FALSE(b.message.empty()) << "sidecar of " << b.name << " lists no expected message";
  const fs::path work = fs::path(testing::TempDir()) / "bad_input" / b.name;
  fs::remove_all(work);
  const fs::path cwd = work / "cwd";
  fs::create_directories(cwd);
  const fs::path out = work / "results";
  std::string cmd = "cd '" + cwd.string() + "' && '" + std::string(DSSDEM_BINARY) + "' " + b.verb +
                    " '" + b.input + "'";
  if (b.verb != "check") cmd += " --out '" + out.string() + "'";
  cmd += " > '" + (work / "stdout").string() + "' 2> '" + (work / "stderr").string() + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);

  const std::string err = slurp(work / "stderr");
  std::size_t lines = 0;
  std::stringstream s(err);
  const std::regex excerpt("  [0-9 ]+ \\| .*");
  for (std::string line; std::getline(s, line);) {
    lines += !line.empty() && !std::regex_match(line, excerpt);
  }
  EXPECT_EQ(lines, 1u) << "one message, got:\n" << err;
  EXPECT_EQ(err.rfind("dssdem: error: ", 0), 0u) << err;
  for (const std::string& m : b.message) {
    EXPECT_NE(err.find(m), std::string::npos) << "the message lacks \"" << m << "\":\n" << err;
  }
  EXPECT_FALSE(fs::exists(out)) << "a refused input created its results folder";
  EXPECT_TRUE(fs::is_empty(cwd)) << "a refused input wrote into the folder it ran in";
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputCorpus, testing::ValuesIn(corpus()),
                         [](const testing::TestParamInfo<BadInput>& i) { return i.param.name; });

}  // namespace

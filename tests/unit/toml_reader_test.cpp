// io::TableReader: every failure is an io::InputError whose message names the file, the line, the
// key, what was found and what was expected (docs/RELIABILITY.md, bad input); a TOML syntax error
// also shows the offending line with a caret under the column.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "io/input_error.hpp"
#include "io/toml_reader.hpp"
#include "scratch_files.hpp"

namespace {

// The message of the InputError that `fn` throws ("" if it throws none).
template <class Fn>
std::string error_of(Fn&& fn) {
  try {
    fn();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

// Expects `message` to hold every one of `parts`.
void expect_parts(const std::string& message, std::initializer_list<std::string> parts) {
  ASSERT_FALSE(message.empty()) << "no InputError was thrown";
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "\"" << part << "\" missing in: " << message;
  }
}

toml::table parse(const std::string& text) {
  return toml::parse(text, std::string("case.toml"));
}

TEST(TableReader, ReadsValuesAndDefaults) {
  const toml::table root = parse(
      "[scene]\n"
      "dt_s = 2.5e-7\n"
      "steps = 40\n"
      "gravity_m_s2 = [0, 0.5, -9.81]\n"
      "damping = \"local\"\n"
      "quiet = true\n");
  io::TableReader top(root, "case.toml", "");
  io::TableReader scene = top.table("scene");
  EXPECT_EQ(scene.number("dt_s", 1.0, io::Bounds::positive()), 2.5e-7);
  EXPECT_EQ(scene.number("absent_s", 3.0), 3.0);
  EXPECT_FALSE(scene.optional_number("also_absent").has_value());
  EXPECT_EQ(scene.integer("steps", 0, 0, 100), 40);
  const dem::Vec3 g = scene.vec3("gravity_m_s2", {});
  EXPECT_EQ(g.x, 0.0);  // an integer element is accepted as a number
  EXPECT_EQ(g.y, 0.5);
  EXPECT_EQ(g.z, -9.81);
  EXPECT_EQ(scene.string("damping", "viscous", {"viscous", "local"}), "local");
  EXPECT_TRUE(scene.boolean("quiet", false));
  EXPECT_NO_THROW(scene.finish());
}

TEST(TableReader, WrongTypeNamesFileLineKey) {
  const toml::table root = parse("[scene]\nsteps = 4\ndt_s = \"fast\"\n");
  io::TableReader scene = io::TableReader(root, "case.toml", "").table("scene");
  expect_parts(error_of([&] { scene.number("dt_s", 1.0, io::Bounds::positive()); }),
               {"case.toml:3:", "[scene] dt_s", "found \"fast\"", "expected a number > 0"});
  expect_parts(error_of([&] { scene.boolean("steps", false); }),
               {"case.toml:2:", "[scene] steps", "found 4", "expected true or false"});
}

TEST(TableReader, IntegerGivenAsFloatIsRefused) {
  const toml::table root = parse("[scene]\nsteps = 1.5\n");
  io::TableReader scene = io::TableReader(root, "case.toml", "").table("scene");
  expect_parts(error_of([&] { scene.integer("steps", 0, 0, 10); }),
               {"case.toml:2:", "[scene] steps", "found 1.5", "expected an integer in [0, 10]"});
}

TEST(TableReader, OutOfRangeNamesTheBounds) {
  const toml::table root =
      parse("[material]\n\ndamping_ratio = 1.5\nfriction = -0.1\nsteps = 11\n");
  io::TableReader mat = io::TableReader(root, "case.toml", "").table("material");
  expect_parts(
      error_of([&] { mat.number("damping_ratio", 0.7, io::Bounds::unit()); }),
      {"case.toml:3:", "[material] damping_ratio", "found 1.5", "expected a number in [0, 1]"});
  expect_parts(error_of([&] { mat.number("friction", 0.0, io::Bounds::non_negative()); }),
               {"case.toml:4:", "[material] friction", "found -0.1", "expected a number >= 0"});
  expect_parts(error_of([&] { mat.integer("steps", 0, 0, 10); }),
               {"case.toml:5:", "[material] steps", "found 11", "expected an integer in [0, 10]"});
}

TEST(TableReader, NotAnAllowedString) {
  const toml::table root = parse("[material]\ndamping = \"sticky\"\n");
  io::TableReader mat = io::TableReader(root, "case.toml", "").table("material");
  expect_parts(error_of([&] {
                 mat.string("damping", "viscous", {"viscous", "local"});
               }),
               {"case.toml:2:", "[material] damping", "found \"sticky\"",
                "expected one of \"viscous\", \"local\""});
}

TEST(TableReader, UnknownKeySuggestsTheNearestKnownOne) {
  const toml::table root = parse("[scene]\ndt_s = 1e-6\nsteps = 10\n\nstepz = 20\n");
  io::TableReader scene = io::TableReader(root, "case.toml", "").table("scene");
  scene.number("dt_s", 1.0);
  scene.integer("steps", 0, 0, 100);
  expect_parts(error_of([&] { scene.finish(); }),
               {"case.toml:5:", "[scene]", "unknown key \"stepz\"", "did you mean \"steps\"?"});
}

TEST(TableReader, UnknownKeyFarFromAnyKnownOneHasNoSuggestion) {
  const toml::table root = parse("[scene]\nsteps = 10\ncompletely_unrelated = 1\n");
  io::TableReader scene = io::TableReader(root, "case.toml", "").table("scene");
  scene.integer("steps", 0, 0, 100);
  const std::string message = error_of([&] { scene.finish(); });
  expect_parts(message, {"case.toml:3:", "unknown key \"completely_unrelated\""});
  EXPECT_EQ(message.find("did you mean"), std::string::npos) << message;
}

TEST(TableReader, MissingRequiredKeyNamesFileLineKey) {
  // A missing key has no line of its own; the table that lacks it (its header, line 3) is where
  // the user must add it.
  const toml::table root = parse("[scene]\nsteps = 1\n[[walls]]\ntype = \"cylinder\"\n");
  io::TableReader top(root, "case.toml", "");
  std::vector<io::TableReader> walls = top.array_of_tables("walls");
  ASSERT_EQ(walls.size(), 1u);
  const std::string message = error_of([&] { walls[0].required_number("radius_m"); });
  expect_parts(message, {"case.toml", "radius_m", "required"});
  EXPECT_TRUE(std::regex_search(message, std::regex("case\\.toml:[0-9]+:")))
      << "no line number in: " << message;
}

TEST(TableReader, NotANumberIsRefused) {
  const toml::table root = parse("[scene]\ndt_s = nan\ngravity_m_s2 = [0.0, inf, 0.0]\n");
  io::TableReader scene = io::TableReader(root, "case.toml", "").table("scene");
  expect_parts(error_of([&] { scene.number("dt_s", 1.0); }),
               {"case.toml:2:", "[scene] dt_s", "found nan", "finite"});
  expect_parts(
      error_of([&] { scene.vec3("gravity_m_s2", {}); }),
      {"case.toml:3:", "[scene] gravity_m_s2", "expected an array of three finite numbers"});
}

TEST(TableReader, VectorOfWrongLength) {
  const toml::table root = parse("[scene]\ngravity_m_s2 = [0.0, -9.81]\n");
  io::TableReader scene = io::TableReader(root, "case.toml", "").table("scene");
  expect_parts(error_of([&] { scene.vec3("gravity_m_s2", {}); }),
               {"case.toml:2:", "[scene] gravity_m_s2", "expected an array of three"});
}

TEST(TableReader, TableExpectedButValueFound) {
  const toml::table root = parse("scene = 3\n");
  io::TableReader top(root, "case.toml", "");
  expect_parts(error_of([&] { top.table("scene"); }),
               {"case.toml:1:", "scene", "found 3", "a table"});
}

TEST(ParseTomlFile, SyntaxErrorGivesFileAndLine) {
  test_files::ScratchDir dir("dssdem-toml");
  const std::string path = dir / "broken.toml";
  test_files::write_text(path, "[scene]\nsteps = 10\ndt_s = = 1e-6\n");
  expect_parts(error_of([&] { io::parse_toml_file(path); }),
               {path + ":3:8: TOML syntax error at `dt_s`", "  3 | dt_s = = 1e-6"});
}

// The lines of a message.
std::vector<std::string> lines_of(const std::string& message) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (std::size_t end; (end = message.find('\n', begin)) != std::string::npos; begin = end + 1) {
    out.push_back(message.substr(begin, end - begin));
  }
  out.push_back(message.substr(begin));
  return out;
}

TEST(ParseTomlText, KeyWithoutValueShowsTheLineAndACaret) {
  const std::string message = error_of(
      [] { io::parse_toml_text("id = \"a\"\n[contact]\nfriction =\nk = 1\n", "case.toml"); });
  const std::vector<std::string> lines = lines_of(message);
  ASSERT_EQ(lines.size(), 3u) << message;
  EXPECT_EQ(lines[0], "case.toml:3:11: TOML syntax error: `friction =` has no value");
  EXPECT_EQ(lines[1], "  3 | friction =");
  EXPECT_EQ(lines[2], "    |           ^");
}

TEST(ParseTomlText, UnclosedTableHeaderNamesTheTable) {
  const std::vector<std::string> lines = lines_of(
      error_of([] { io::parse_toml_text("id = \"a\"\n\n\n[specimen\nd = 1\n", "case.toml"); }));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "case.toml:4:10: TOML syntax error in [specimen]: expected ']', saw '\\n'");
  EXPECT_EQ(lines[1], "  4 | [specimen");
  EXPECT_EQ(lines[2], "    |          ^");
}

TEST(ParseTomlText, RedefinedKeyNamesTheKey) {
  const std::vector<std::string> lines =
      lines_of(error_of([] { io::parse_toml_text("[specimen]\nd = 1\nd = 2\n", "c.toml"); }));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "c.toml:3:5: TOML syntax error at `d`: cannot redefine existing integer 'd'");
  EXPECT_EQ(lines[2], "    |     ^");
}

TEST(ParseTomlText, BracketOnlyLineIsAnErrorWithoutATableName) {
  // A line of brackets alone names no table: the message still places it (found by fuzzing).
  const std::vector<std::string> lines =
      lines_of(error_of([] { io::parse_toml_text("id = \"a\"\n[\nd = 1\n", "c.toml"); }));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("c.toml:2:", 0), 0u) << lines[0];
  EXPECT_EQ(lines[0].find(" in ["), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1], "  2 | [");
}

TEST(ParseTomlText, OtherLinesNameTheConstructAndKeepTabsUnderTheCaret) {
  // The second line of an array: no key of its own; a tab before the error stays a tab below.
  const std::vector<std::string> lines =
      lines_of(error_of([] { io::parse_toml_text("a = [1,\n\t2 3]\n", "c.toml"); }));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("c.toml:2:4: TOML syntax error: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("(while parsing array)"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1], "  2 | \t2 3]");
  EXPECT_EQ(lines[2], "    | \t  ^");
}

TEST(ParseTomlFile, MissingFileNamesIt) {
  expect_parts(error_of([] { io::parse_toml_file("/nonexistent/dir/case.toml"); }),
               {"/nonexistent/dir/case.toml", "cannot open"});
}

TEST(EditDistance, Levenshtein) {
  EXPECT_EQ(io::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(io::edit_distance("dt_s", "dt_s"), 0u);
  EXPECT_EQ(io::edit_distance("dt_s", "dt_ss"), 1u);
  EXPECT_EQ(io::edit_distance("", "abc"), 3u);
}

TEST(Bounds, OpenAndClosedEnds) {
  EXPECT_FALSE(io::Bounds::positive().contains(0.0));
  EXPECT_TRUE(io::Bounds::positive().contains(1e-300));
  EXPECT_TRUE(io::Bounds::non_negative().contains(0.0));
  EXPECT_TRUE(io::Bounds::unit().contains(1.0));
  EXPECT_FALSE(io::Bounds::unit().contains(1.0 + 1e-15));
  EXPECT_FALSE(io::Bounds{}.contains(std::nan("")));
  EXPECT_FALSE(io::Bounds{}.contains(INFINITY));
}

}  // namespace

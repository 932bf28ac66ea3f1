// io::read_ball_csv: header `id,x_m,y_m,z_m,radius_m[,vx_m_s,vy_m_s,vz_m_s]` in any column order;
// every defect is an io::InputError naming the file, the line and the column or what is wrong.
#include <gtest/gtest.h>

#include <string>

#include "io/ball_csv.hpp"
#include "io/input_error.hpp"
#include "scratch_files.hpp"

namespace {

class BallCsv : public ::testing::Test {
 protected:
  // Writes `text` to a ball file and returns the InputError message of reading it ("" if none).
  std::string error_reading(const std::string& text) {
    test_files::write_text(path(), text);
    try {
      io::read_ball_csv(path());
    } catch (const io::InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string path() const { return dir_ / "balls.csv"; }
  void expect_parts(const std::string& message, std::initializer_list<std::string> parts) {
    ASSERT_FALSE(message.empty()) << "no InputError was thrown";
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "\"" << part << "\" missing in: " << message;
    }
  }

  test_files::ScratchDir dir_{"dssdem-csv"};
};

TEST_F(BallCsv, ReadsPositionsRadiiAndVelocitiesInAnyColumnOrder) {
  test_files::write_text(path(),
                         "radius_m,id,z_m,y_m,x_m,vz_m_s,vy_m_s,vx_m_s\n"
                         "0.001,7,0.3,0.2,0.1,-3,-2,-1\n"
                         "\n"
                         "2.5e-4, 9, 1e-3, 0, -0.5, 0, 0, 4.25\r\n");
  const std::vector<io::BallRecord> balls = io::read_ball_csv(path());
  ASSERT_EQ(balls.size(), 2u);
  EXPECT_EQ(balls[0].id, 7);
  EXPECT_EQ(balls[0].position_m.x, 0.1);
  EXPECT_EQ(balls[0].position_m.y, 0.2);
  EXPECT_EQ(balls[0].position_m.z, 0.3);
  EXPECT_EQ(balls[0].radius_m, 0.001);
  EXPECT_EQ(balls[0].velocity_m_s.x, -1.0);
  EXPECT_EQ(balls[0].velocity_m_s.y, -2.0);
  EXPECT_EQ(balls[0].velocity_m_s.z, -3.0);
  EXPECT_EQ(balls[1].id, 9);
  EXPECT_EQ(balls[1].radius_m, 2.5e-4);
  EXPECT_EQ(balls[1].position_m.x, -0.5);
  EXPECT_EQ(balls[1].velocity_m_s.x, 4.25);
}

TEST_F(BallCsv, VelocitiesDefaultToRest) {
  test_files::write_text(path(), "id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001\n");
  const std::vector<io::BallRecord> balls = io::read_ball_csv(path());
  ASSERT_EQ(balls.size(), 1u);
  EXPECT_EQ(balls[0].velocity_m_s.x, 0.0);
  EXPECT_EQ(balls[0].velocity_m_s.y, 0.0);
  EXPECT_EQ(balls[0].velocity_m_s.z, 0.0);
}

TEST_F(BallCsv, RecordsEachBallsLine) {
  test_files::write_text(path(), "id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001\n\n \n5,0,0,0.01,0.001\n");
  const std::vector<io::BallRecord> balls = io::read_ball_csv(path());
  ASSERT_EQ(balls.size(), 2u);
  EXPECT_EQ(balls[0].line, 2u);
  EXPECT_EQ(balls[1].line, 5u) << "blank lines count";
}

TEST_F(BallCsv, PositionsOnlyRefusesVelocityColumns) {
  // A specimen's balls file ([specimen] balls_file) holds centres and radii only.
  test_files::write_text(path(), "id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001\n");
  EXPECT_EQ(io::read_ball_csv(path(), io::BallColumns::positions_only).size(), 1u);
  test_files::write_text(path(),
                         "id,x_m,y_m,z_m,radius_m,vx_m_s,vy_m_s,vz_m_s\n1,0,0,0,0.001,0,0,0\n");
  try {
    io::read_ball_csv(path(), io::BallColumns::positions_only);
    FAIL() << "a velocity column was accepted";
  } catch (const io::InputError& e) {
    expect_parts(e.what(), {path() + ":1:", "unknown column \"vx_m_s\"",
                            "expected id,x_m,y_m,z_m,radius_m (no velocity columns)"});
  }
}

TEST_F(BallCsv, MissingColumn) {
  expect_parts(error_reading("id,x_m,y_m,z_m\n1,0,0,0\n"),
               {path() + ":1:", "missing column \"radius_m\""});
}

TEST_F(BallCsv, UnknownColumn) {
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m,colour\n1,0,0,0,0.001,3\n"),
               {path() + ":1:", "unknown column \"colour\""});
}

TEST_F(BallCsv, IncompleteVelocitySet) {
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m,vx_m_s\n1,0,0,0,0.001,3\n"),
               {path() + ":1:", "vx_m_s,vy_m_s,vz_m_s"});
}

TEST_F(BallCsv, DuplicateId) {
  expect_parts(
      error_reading("id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001\n2,1,0,0,0.001\n1,2,0,0,0.001\n"),
      {path() + ":4:", "duplicate id 1"});
}

TEST_F(BallCsv, NonNumericValue) {
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\n1,0,zero,0,0.001\n"),
               {path() + ":2:", "y_m", "found \"zero\"", "expected a finite number"});
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001x\n"),
               {path() + ":2:", "radius_m", "found \"0.001x\""});
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\nfirst,0,0,0,0.001\n"),
               {path() + ":2:", "id", "found \"first\"", "expected an integer"});
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\n1,nan,0,0,0.001\n"),
               {path() + ":2:", "x_m", "found \"nan\"", "finite"});
}

TEST_F(BallCsv, RadiusMustBePositive) {
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001\n2,1,0,0,0\n"),
               {path() + ":3:", "radius_m", "found 0", "expected a number > 0"});
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\n1,0,0,0,-0.001\n"),
               {path() + ":2:", "radius_m", "found -0.001", "expected a number > 0"});
}

TEST_F(BallCsv, WrongFieldCount) {
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001\n2,0,0,0.001\n"),
               {path() + ":3:", "4 fields, expected 5"});
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\n1,0,0,0,0.001,9\n"),
               {path() + ":2:", "6 fields, expected 5"});
}

TEST_F(BallCsv, EmptyFileAndNoBalls) {
  expect_parts(error_reading(""), {path(), "empty file"});
  expect_parts(error_reading("id,x_m,y_m,z_m,radius_m\n"), {path(), "no balls"});
}

TEST_F(BallCsv, MissingFile) {
  try {
    io::read_ball_csv(dir_ / "absent.csv");
    ADD_FAILURE() << "no InputError for a missing file";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir_ / "absent.csv"), std::string::npos) << e.what();
  }
}

}  // namespace

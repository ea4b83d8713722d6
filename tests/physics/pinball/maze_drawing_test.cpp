// tests/physics/pinball/maze_drawing_test.cpp: drawing writes a valid PNG
// (checked by its signature and header) and a valid SVG (checked as text),
// with and without a trajectory; other extensions are refused.
#include "physics/pinball/maze_drawing.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace pinball {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

uint32_t be32(const std::string& s, size_t at) {
  auto b = [&](size_t i) { return static_cast<uint32_t>(static_cast<unsigned char>(s[at + i])); };
  return b(0) << 24 | b(1) << 16 | b(2) << 8 | b(3);
}

class MazeDrawing : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(SBB_BINARY_DIR) / "test-output" / "maze_drawing";
    fs::create_directories(dir_);
    maze_ = worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_pockets.maze").maze;
    traj_.label_names = {"host 3", "host 7"};
    for (int i = 0; i < 50; ++i) {
      traj_.states.push_back({0.05 + 0.01 * i, 0.05 + 0.004 * i, 0.5, 0.2});
      traj_.labels.push_back(i < 20 ? 0 : (i < 45 ? 1 : -1));
    }
  }
  fs::path dir_;
  std::shared_ptr<const worlds::Maze> maze_;
  physics::Trajectory traj_;
};

TEST_F(MazeDrawing, WritesAValidPng) {
  const physics::Trajectory* none = nullptr;
  for (const physics::Trajectory* t : {none, static_cast<const physics::Trajectory*>(&traj_)}) {
    fs::path out = dir_ / (t ? "with_trajectory.png" : "maze.png");
    fs::remove(out);
    draw_maze(*maze_, out, t, DrawOptions{300, true});
    std::string png = read(out);
    ASSERT_GT(png.size(), 100u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(png.substr(12, 4), "IHDR");
    // The maze is 300 x 300; the legend (exit, starts, the episode's
    // markers and labels) stands beside it, never over its corner walls
    // (issue 14), so the picture is wider than tall.
    EXPECT_GT(be32(png, 16), 300u + 100u);  // width
    EXPECT_EQ(be32(png, 20), 300u);         // height
    EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
  }
}

TEST_F(MazeDrawing, WritesAValidSvg) {
  fs::path out = dir_ / "with_trajectory.svg";
  fs::remove(out);
  draw_maze(*maze_, out, &traj_);
  std::string svg = read(out);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("height=\"800"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // One filled path per obstacle at least.
  size_t paths = 0;
  for (size_t at = svg.find("<path"); at != std::string::npos; at = svg.find("<path", at + 1)) ++paths;
  EXPECT_GE(paths, maze_->polygons.size());
}

TEST_F(MazeDrawing, RefusesOtherFormats) {
  EXPECT_THROW(draw_maze(*maze_, dir_ / "maze.jpg", nullptr), std::runtime_error);
  EXPECT_THROW(draw_maze(*maze_, dir_ / "no-such-dir" / "maze.png", nullptr), std::runtime_error);
}

}  // namespace
}  // namespace pinball

// tests/experiments/cli/video_test.cpp: experiments/cli/video.h
// without a run file: frame titles, the bids line of a logged step, the
// frames of a hand-made episode, and the encoder lookup's errors. The whole
// command (a run file filmed and read back with ffprobe) is tested by
// tests/python/video_test.py.
#include "experiments/cli/video.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "physics/registry.h"
#include "base/config.h"
#include "tests/support/scratch.h"

namespace runfile {
namespace {

// Sets an environment variable for one scope.
class EnvVar {
 public:
  EnvVar(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  ~EnvVar() {
    if (had_) setenv(name_.c_str(), old_.c_str(), 1);
    else unsetenv(name_.c_str());
  }

 private:
  std::string name_, old_;
  bool had_ = false;
};

// A two-step level-1 episode: path columns level 0 and 1.
LoggedEpisode two_steps() {
  LoggedEpisode e;
  e.info.length = 2;
  e.info.level = 1;
  e.path_levels = 2;
  e.actions = {4, 0};
  e.path_host_id = {7, 12, 8, 12};
  e.path_symbiont = {40, 3, 41, 3};
  e.path_bid = {0.5, 1.25, -2.0, 1.0};
  return e;
}

TEST(Video, FrameTitleJoinsItsParts) {
  EXPECT_EQ(frame_title("run seed 1, episode 0 (test)", 3, 10, "action +x", {"level 0: a", "b"}),
            "run seed 1, episode 0 (test); step 3 of 10, action +x; level 0: a; b");
  EXPECT_EQ(frame_title("", 2, -1, "start", {}), "step 2, start");
  EXPECT_EQ(frame_title("", 0, 5, "", {}), "step 0 of 5");
}

TEST(Video, LoggedBidsTopLevelFirst) {
  const LoggedEpisode e = two_steps();
  const std::vector<std::string> b = logged_bids(e, 1);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], "level 1: host 12, symbiont 3 bids 1");
  EXPECT_EQ(b[1], "level 0: host 8, symbiont 41 bids -2");
  EXPECT_TRUE(logged_bids(e, 2).empty());  // the final state decides nothing
  EXPECT_TRUE(logged_bids(e, -1).empty());
}

TEST(Video, FilmHasAFramePerStateEndingWithTheOutcome) {
  sbb::Config cfg = sbb::Config::from_string(
      "[domain]\nname = \"pinball\"\nworld = \"" SBB_SOURCE_DIR "/data/worlds/pinball_hard.maze\"\n"
      "plant = \"reference\"\n", "<test>");
  std::unique_ptr<sbb::Task> task = physics::make_task(cfg);
  LoggedEpisode e = two_steps();
  e.raw_dim = 4;
  e.raw_states = {0.2, 0.9, 0, 0, 0.21, 0.9, 0, 0, 0.22, 0.9, 0, 0};
  e.info.outcome.reason = 1;  // "budget"
  e.info.outcome.G = 0.0;
  const EpisodeFilm film = episode_film(e, *task, "h");
  ASSERT_EQ(film.frames(), 3u);
  EXPECT_EQ(film.whole.states.size(), 3u);
  EXPECT_EQ(film.titles[0].rfind("h; step 0 of 2, action none; level 1: host 12", 0), 0u) << film.titles[0];
  EXPECT_EQ(film.titles[1].rfind("h; step 1 of 2, action +x", 0), 0u) << film.titles[1];
  EXPECT_EQ(film.titles[2], "h; step 2 of 2, end: budget, G 0");

  sbb::testing::ScratchDir dir("sbb-video-test");
  const physics::Domain& d = physics::find_domain("pinball");
  draw_frame(d, SBB_SOURCE_DIR "/data/worlds/pinball_hard.maze", film, 2, dir.path() / "f.png");
  EXPECT_GT(std::filesystem::file_size(dir.path() / "f.png"), 1000u);
  EXPECT_THROW(draw_frame(d, SBB_SOURCE_DIR "/data/worlds/pinball_hard.maze", film, 3,
                          dir.path() / "g.png"),
               std::out_of_range);
}

TEST(Video, NoEncoderIsAClearError) {
  sbb::testing::ScratchDir dir("sbb-video-test");
  EnvVar ffmpeg("SBB_FFMPEG", nullptr);
  EnvVar path("PATH", dir.path().c_str());
  try {
    find_ffmpeg();
    FAIL() << "found an ffmpeg in an empty folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no video encoder: ffmpeg was not found on PATH"), std::string::npos)
        << e.what();
  }
  EnvVar bad("SBB_FFMPEG", (dir.path() / "nothing").c_str());
  EXPECT_THROW(find_ffmpeg(), std::runtime_error);
}

}  // namespace
}  // namespace runfile

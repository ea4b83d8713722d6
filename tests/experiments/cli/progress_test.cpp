// tests/experiments/cli/progress_test.cpp: the progress line's pieces.
#include "experiments/cli/progress.h"

#include <gtest/gtest.h>

#include <sstream>
#include <vector>

namespace cli {
namespace {

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(format_duration(0), "0s");
  EXPECT_EQ(format_duration(59.4), "59s");
  EXPECT_EQ(format_duration(61), "1m01s");
  EXPECT_EQ(format_duration(3725), "1h02m");
}

TEST(Progress, PrintsPhaseAndGenerationLines) {
  sbb::RunConfig rc;
  sbb::PhaseConfig ph;
  ph.generations = 4;
  ph.points = "start";
  ph.reward = "budget";
  rc.phases = {ph, ph};
  std::ostringstream out;
  Progress p(rc, out, false);
  sbb::RunState state;
  p.on_phase_start(state, ph);
  sbb::GenerationStats st;
  st.phase = 0;
  st.phase_generation = 0;
  st.shared_max = 2.5;
  st.episodes = 100;
  st.seconds = 0.5;
  state.phase_generation = 1;
  p.on_generation(state, st);
  std::string s = out.str();
  EXPECT_NE(s.find("phase 1/2: new level, 4 generations, points \"start\""), std::string::npos) << s;
  EXPECT_NE(s.find("gen 1/4"), std::string::npos) << s;
  EXPECT_NE(s.find("fitness max 2.500"), std::string::npos) << s;
  EXPECT_NE(s.find("200 ep/s"), std::string::npos) << s;
  // 7 generations left at 0.5 s each.
  EXPECT_NE(s.find("left 4s"), std::string::npos) << s;
  std::ostringstream quiet_out;
  Progress q(rc, quiet_out, true);
  q.on_generation(state, st);
  EXPECT_TRUE(quiet_out.str().empty());
}

// Issue 20 bug 9: the last generation does not promise "left 0s", and the
// end-of-run work has lines of its own, its time left at first from the
// training's rate (here 2 s for 100 episodes: 500 episodes are 10 s).
TEST(Progress, EndOfRunWorkHasItsOwnTimeLeft) {
  sbb::RunConfig rc;
  sbb::PhaseConfig ph;
  ph.generations = 1;
  rc.phases = {ph};
  std::ostringstream out;
  Progress p(rc, out, false);
  sbb::RunState state;
  sbb::GenerationStats st;
  st.episodes = 100;
  st.seconds = 2.0;
  state.phase_generation = 0;  // the schedule moved on: the run's end
  p.on_generation(state, st);
  const std::vector<runfile::EndOfRunStep> plan = {{"selecting the champion", 400},
                                                   {"recording test episodes", 100},
                                                   {"writing the run file", 0}};
  p.on_end_of_run(plan, 0);
  std::string s = out.str();
  EXPECT_EQ(s.find("left 0s"), std::string::npos) << s;
  EXPECT_NE(s.find("gen 1/1"), std::string::npos) << s;
  EXPECT_NE(s.find("evolution done, end-of-run work next"), std::string::npos) << s;
  EXPECT_NE(s.find("end of run 1/3: selecting the champion (400 episodes)  left 10s\n"),
            std::string::npos) << s;
  p.on_end_of_run(plan, 2);
  EXPECT_NE(out.str().find("end of run 3/3: writing the run file  left "), std::string::npos) << out.str();
  p.on_end_of_run(plan, 3);
  EXPECT_NE(out.str().find("end of run done in "), std::string::npos) << out.str();
  std::ostringstream quiet_out;
  Progress q(rc, quiet_out, true);
  q.on_end_of_run(plan, 0);
  EXPECT_TRUE(quiet_out.str().empty());
}

}  // namespace
}  // namespace cli

// tests/experiments/cli/progress_test.cpp: the progress line's pieces.
#include "experiments/cli/progress.h"

#include <gtest/gtest.h>

#include <sstream>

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

}  // namespace
}  // namespace cli

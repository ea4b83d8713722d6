// tests/runfile/layout_test.cpp: another client reads what we
// write. h5py (experiments/scripts/check_layout.py) finds the documented
// layout in a run file and in its Minari export, with the counts C++ knows;
// h5dump reads the run file; the plotting script draws an episode and the
// learning curves from it.
#include <gtest/gtest.h>

#include <filesystem>

#include "runfile/minari.h"
#include "tests/support/run_support.h"
#include "tests/support/shell.h"

namespace runfile {
namespace {

namespace fs = std::filesystem;
using testing::Experiment;
using testing::TempDir;

using Result = sbb::testing::ShellResult;
using sbb::testing::shell;

const std::string kPython = "/usr/bin/python3";

std::string script(const std::string& name) {
  return std::string(SBB_SOURCE_DIR) + "/experiments/scripts/" + name;
}

struct Written : ::testing::Test {
  TempDir dir;
  std::string path;
  testing::Finished run;
  void SetUp() override {
    Experiment e(testing::kCorridorConfig);
    path = dir.file("run.h5");
    run = testing::run_recorded(e, path);
  }
};

TEST_F(Written, H5pyFindsTheDocumentedLayout) {
  const std::string out = dir.file("minari");
  RunFile file = RunFile::open(path);
  export_minari(file, out, "all");
  const RunInfo& i = file.info();
  const std::string cmd = kPython + " " + script("check_layout.py") + " " + path + " --minari " +
                          out + " --episodes " + std::to_string(i.episodes) + " --steps " +
                          std::to_string(i.steps) + " --generations " +
                          std::to_string(i.generations) + " --levels 2 --champion " +
                          std::to_string(run.report.host_id) + " --test-solved " +
                          std::to_string(run.report.test.solved);
  Result r = shell(cmd);
  EXPECT_EQ(r.code, 0) << cmd << "\n" << r.output;
  EXPECT_NE(r.output.find("layout ok"), std::string::npos) << r.output;
}

TEST_F(Written, TheLayoutCheckCanFail) {
  // Wrong expectations must make the checker fail, or it proves nothing.
  const RunInfo i = RunFile::open(path).info();
  Result r = shell(kPython + " " + script("check_layout.py") + " " + path + " --episodes " +
                   std::to_string(i.episodes + 1));
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("episodes"), std::string::npos) << r.output;
}

TEST_F(Written, H5dumpReadsTheRunFile) {
  Result r = shell("h5dump -H " + path);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* part : {"GROUP \"steps\"", "DATASET \"path_bid\"", "\"FALSE\"",
                           "ATTRIBUTE \"layout_version\"", "GROUP \"checkpoint\""})
    EXPECT_NE(r.output.find(part), std::string::npos) << part;
}

TEST_F(Written, ThePlotScriptDrawsAnEpisodeAndTheCurves) {
  const std::string out = dir.file("plots");
  const std::string cmd = "MPLBACKEND=Agg " + kPython + " " + script("plot_run.py") + " " + path +
                          " --episode 3 --out " + out;
  Result r = shell(cmd);
  ASSERT_EQ(r.code, 0) << cmd << "\n" << r.output;
  for (const char* name : {"curves.png", "episode_3.png"}) {
    const fs::path p = fs::path(out) / name;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 5000u) << p;
  }
}

}  // namespace
}  // namespace runfile

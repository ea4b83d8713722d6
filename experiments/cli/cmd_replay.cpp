// experiments/cli/cmd_replay.cpp: `sbb replay RUN.h5 --episode N`: a logged
// episode re-simulated and checked bit for bit, optionally drawn or filmed;
// for SBB's run files (experiments/cli/commands.h) and the baselines'.
#include <iostream>
#include <memory>
#include <stdexcept>

#include "baselines/run/commands.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/subcommands.h"
#include "runfile/baseline_file.h"

namespace cli {

namespace {

int replay(const runfile::ReplayOptions& o) {
  if (!baselines::is_baseline_file(o.run_file))
    return runfile::replay_command(o, std::cout, std::cerr);
  if (!o.video.empty())
    throw std::runtime_error("--video: " + o.run_file +
                             " is a baseline learner's run file; "
                             "--video draws SBB's episodes (use --draw)");
  return baselines::replay_command(o.run_file, o.episode, o.draw, std::cout, std::cerr);
}

}  // namespace

Subcommand add_replay(CLI::App& app) {
  auto options = std::make_shared<runfile::ReplayOptions>();
  runfile::ReplayOptions& o = *options;
  CLI::App* cmd = app.add_subcommand(
      "replay", "Re-simulate a logged episode and check that every logged state is reproduced");
  cmd->add_option("run_file", o.run_file, "Run file (.h5)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--episode", o.episode, "Episode index in the log, 0-based")
      ->capture_default_str();
  cmd->add_flag("--policy", o.policy, "Re-run the logged host instead of the logged actions");
  cmd->add_option("--draw", o.draw,
                  "Also draw the world and the trajectory coloured by meta action "
                  "(OUT.png or OUT.svg)");
  cmd->add_option("--video", o.video,
                  "Also write the episode as a video, a frame per state with the step, the "
                  "action and the bids (OUT.mp4 or OUT.gif; needs ffmpeg)");
  cmd->add_option("--fps", o.fps, "Frames a second of --video")->capture_default_str();
  return {cmd, [options](int&, char**&) { return replay(*options); }};
}

}  // namespace cli

// experiments/runfile/video.h: episodes as video (`sbb replay RUN --episode N
// --video OUT.mp4|OUT.gif`, and the frames of sbb_testbed's render()). Each
// frame is the domain's own drawing (Domain::draw_world: the world and the
// path so far) with the step, the action and the bids as its title; the
// frames are encoded by Debian's ffmpeg binary (no hand-written encoder).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/runfile/episode_log.h"
#include "physics/registry.h"
#include "sbb/environment.h"

namespace runfile {

// The title of a frame ("; " breaks lines in the drawings): `heading` (if
// any), "step K of N" (N < 0: "step K"), `what` ("action +x", "end: exit";
// empty: nothing), then one line per entry of `bids` (e.g. "level 1: host
// 12, symbiont 40 bids 0.734").
std::string frame_title(const std::string& heading, int64_t step, int64_t steps,
                        const std::string& what, const std::vector<std::string>& bids);

// The bids line of a logged step: what decided at each level, top first.
std::vector<std::string> logged_bids(const LoggedEpisode& e, int64_t step);

// The ffmpeg binary: $SBB_FFMPEG if set, else `ffmpeg` found on PATH.
// Throws std::runtime_error saying how to get one if there is none.
std::filesystem::path find_ffmpeg();

// Draws one PNG per state of `whole` (frame k: states 0..k, the whole
// episode's legend so every frame has the same layout, `titles[k]`) into
// `dir` as frame_000000.png, ... and encodes them to `out` (.mp4: H.264
// where ffmpeg has it, yuv420p; .gif: a palette made from the frames) at
// `fps` frames a second. Frames that differ in size are padded (white) to
// the largest, so that every frame has one even size. Throws std::runtime_error naming `out` (the encoder's own
// message included) on failure.
void write_video(const physics::Domain& domain, const std::string& world_file,
                 const physics::Trajectory& whole, const std::vector<std::string>& titles,
                 const std::filesystem::path& dir, const std::filesystem::path& out, double fps);

}  // namespace runfile

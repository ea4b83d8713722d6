// experiments/cli/video.h: episodes as video (`sbb replay RUN --episode N
// --video OUT.mp4|OUT.gif`, and the frames of sbb_testbed's render()). Each
// frame is the domain's own drawing (Domain::draw_world: the world and the
// path so far) with the step, the action and the bids as its title; the
// frames are encoded by Debian's ffmpeg binary (no hand-written encoder).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "physics/registry.h"
#include "runfile/episode_log.h"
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

// An episode's frames: the whole trajectory (episode_trajectory: raw
// states labelled by the meta action in use) and one title per state. Frame
// k shows states 0..k under the whole episode's legend (so every frame has
// the same layout), titled with `heading`, the step, the action taken from
// state k and the bids that chose it; the last frame, the end and G.
struct EpisodeFilm {
  physics::Trajectory whole;
  std::vector<std::string> titles;  // one per state
  size_t frames() const { return titles.size(); }
};
EpisodeFilm episode_film(const LoggedEpisode& e, const sbb::Task& task, const std::string& heading);

// Draws frame k of `film` to `png` with the domain's draw_world.
void draw_frame(const physics::Domain& domain, const std::string& world_file,
                const EpisodeFilm& film, size_t k, const std::filesystem::path& png);

// Draws every frame of `film` into `dir` as frame_000000.png, ... and
// encodes them to `out` (.mp4: H.264 where ffmpeg has it, yuv420p; .gif: a
// palette made from the frames) at `fps` frames a second. Frames that
// differ in size are padded (white) to the largest, so that every frame
// has one even size. Throws std::runtime_error naming `out` (the encoder's
// own message included) on failure.
void write_video(const physics::Domain& domain, const std::string& world_file,
                 const EpisodeFilm& film, const std::filesystem::path& dir,
                 const std::filesystem::path& out, double fps);

}  // namespace runfile

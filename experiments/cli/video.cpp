// experiments/cli/video.cpp: episode videos (see video.h).
#include "experiments/cli/video.h"

#include <cairo.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "experiments/cli/commands.h"
#include "base/format.h"

namespace runfile {

namespace fs = std::filesystem;

std::string frame_title(const std::string& heading, int64_t step, int64_t steps,
                        const std::string& what, const std::vector<std::string>& bids) {
  std::string t = heading.empty() ? "" : heading + "; ";
  t += "step " + std::to_string(step) + (steps >= 0 ? " of " + std::to_string(steps) : "");
  if (!what.empty()) t += ", " + what;
  for (const std::string& b : bids) t += "; " + b;
  return t;
}

std::vector<std::string> logged_bids(const LoggedEpisode& e, int64_t step) {
  std::vector<std::string> out;
  if (step < 0 || step >= e.info.length || e.path_levels <= 0) return out;
  const auto L = static_cast<size_t>(e.path_levels);
  for (int l = std::min(e.info.level, e.path_levels - 1); l >= 0; --l) {
    const size_t k = static_cast<size_t>(step) * L + static_cast<size_t>(l);
    if (e.path_symbiont[k] < 0) continue;
    char bid[32];
    std::snprintf(bid, sizeof bid, "%.4g", e.path_bid[k]);
    out.push_back("level " + std::to_string(l) + ": host " + std::to_string(e.path_host_id[k]) +
                  ", symbiont " + std::to_string(e.path_symbiont[k]) + " bids " + bid);
  }
  return out;
}

fs::path find_ffmpeg() {
  if (const char* given = std::getenv("SBB_FFMPEG"); given && *given) {
    if (access(given, X_OK) == 0) return given;
    throw std::runtime_error(std::string("no video encoder: SBB_FFMPEG=") + given +
                             " is not an executable file");
  }
  if (const char* path = std::getenv("PATH")) {
    std::stringstream dirs(path);
    std::string d;
    while (std::getline(dirs, d, ':')) {
      if (d.empty()) continue;
      fs::path p = fs::path(d) / "ffmpeg";
      if (access(p.c_str(), X_OK) == 0) return p;
    }
  }
  throw std::runtime_error("no video encoder: ffmpeg was not found on PATH (Debian: apt-get "
                           "install ffmpeg; or set SBB_FFMPEG to an ffmpeg binary)");
}

namespace {

// Runs `args` (args[0] the program) with stdout and stderr into `log`;
// returns the exit status (-1 if it could not start).
int run(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tail_of(const fs::path& log) {
  std::ifstream in(log);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (all.size() > 2000) all = "..." + all.substr(all.size() - 2000);
  while (!all.empty() && (all.back() == '\n' || all.back() == ' ')) all.pop_back();
  return all;
}

void png_size(const fs::path& png, int& w, int& h) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    throw std::runtime_error("cannot read the drawn frame " + png.string());
  }
  w = cairo_image_surface_get_width(s);
  h = cairo_image_surface_get_height(s);
  cairo_surface_destroy(s);
}

// Rewrites `png` as a `w` x `h` picture: itself at the top left on white.
void pad_png(const fs::path& png, int w, int h) {
  cairo_surface_t* in = cairo_image_surface_create_from_png(png.c_str());
  cairo_surface_t* out = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(out);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_surface(cr, in, 0, 0);
  cairo_paint(cr);
  cairo_destroy(cr);
  const bool ok = cairo_surface_status(in) == CAIRO_STATUS_SUCCESS &&
                  cairo_surface_write_to_png(out, png.c_str()) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(in);
  cairo_surface_destroy(out);
  if (!ok) throw std::runtime_error("cannot pad the drawn frame " + png.string());
}

}  // namespace

EpisodeFilm episode_film(const LoggedEpisode& e, const sbb::Task& task, const std::string& heading) {
  EpisodeFilm film;
  film.whole = episode_trajectory(e, task);
  const std::vector<std::string> actions = task.action_names();
  const std::vector<std::string> reasons = task.end_reasons();
  const int64_t n = e.info.length;
  for (int64_t k = 0; k <= n; ++k) {
    std::string what;
    if (k < n) {
      const auto a = static_cast<size_t>(e.actions[static_cast<size_t>(k)]);
      what = "action " + (a < actions.size() ? actions[a] : std::to_string(a));
    } else {
      const auto reason = static_cast<size_t>(e.info.outcome.reason);
      what = std::string("end") + (reason < reasons.size() ? ": " + reasons[reason] : "") + ", G " +
             sbb::format_number(e.info.outcome.G);
    }
    film.titles.push_back(frame_title(heading, k, n, what, logged_bids(e, k)));
  }
  return film;
}

void draw_frame(const physics::Domain& domain, const std::string& world_file,
                const EpisodeFilm& film, size_t k, const fs::path& png) {
  if (k >= film.frames() || film.whole.states.size() != film.frames())
    throw std::out_of_range("frame " + std::to_string(k) + " of an episode of " +
                            std::to_string(film.frames()) + " frames");
  const physics::Trajectory& whole = film.whole;
  physics::Trajectory t;
  t.states.assign(whole.states.begin(), whole.states.begin() + static_cast<std::ptrdiff_t>(k + 1));
  t.labels.assign(whole.labels.begin(), whole.labels.begin() + static_cast<std::ptrdiff_t>(k + 1));
  t.label_names = whole.label_names;
  t.title = film.titles[k];
  domain.draw_world(world_file, png, &t);
}

void write_video(const physics::Domain& domain, const std::string& world_file,
                 const EpisodeFilm& film, const fs::path& dir, const fs::path& out, double fps) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".mp4" && ext != ".gif")
    throw std::runtime_error("--video: expected an .mp4 or .gif file, got \"" + out.string() + "\"");
  if (!(fps > 0.0 && fps <= 1000.0)) throw std::runtime_error("--fps: expected a number in (0, 1000]");
  const fs::path ffmpeg = find_ffmpeg();  // before drawing anything

  int width = 0, height = 0;
  std::vector<std::pair<int, int>> sizes;
  for (size_t k = 0; k < film.frames(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", k);
    draw_frame(domain, world_file, film, k, dir / name);
    int w = 0, h = 0;
    png_size(dir / name, w, h);
    width = std::max(width, w);
    height = std::max(height, h);
    sizes.emplace_back(w, h);
  }
  // One size for every frame (an encoder's filters restart, and a GIF's
  // palette is lost, when the size changes), even for yuv420p.
  width += width % 2;
  height += height % 2;
  for (size_t k = 0; k < sizes.size(); ++k) {
    if (sizes[k] == std::make_pair(width, height)) continue;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", k);
    pad_png(dir / name, width, height);
  }
  const std::string filter =
      ext == ".gif" ? "split[a][b];[a]palettegen[p];[b][p]paletteuse" : "format=yuv420p";
  std::vector<std::string> args = {ffmpeg.string(), "-nostdin", "-y", "-loglevel", "error",
                                   "-framerate", sbb::format_number(fps),
                                   "-i", (dir / "frame_%06d.png").string(), "-vf", filter};
  if (ext == ".mp4") args.insert(args.end(), {"-movflags", "+faststart"});
  args.push_back(out.string());
  const fs::path log = dir / "ffmpeg.log";
  const int status = run(args, log);
  if (status != 0)
    throw std::runtime_error("--video: " + ffmpeg.string() + " could not encode " + out.string() +
                             " (exit " + std::to_string(status) + "): " + tail_of(log));
}

}  // namespace runfile

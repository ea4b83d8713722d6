// experiments/cli/info.cpp: `sbb info RUN.h5` (see info.h); a baseline's
// file is baselines/run/'s to print.
#include "experiments/cli/info.h"

#include <filesystem>
#include <ostream>

#include "baselines/run/commands.h"
#include "experiments/cli/commands.h"
#include "runfile/baseline_file.h"
#include "runfile/run_file.h"
#include "base/config.h"
#include "base/format.h"

namespace cli {
namespace {

// "43.2 MB", "812 kB", "96 B".
std::string file_size(uintmax_t bytes) {
  const double b = static_cast<double>(bytes);
  auto one_decimal = [](double v) { return sbb::format_number(static_cast<double>(static_cast<int64_t>(v * 10 + 0.5)) / 10); };
  if (b >= 1e6) return one_decimal(b / 1e6) + " MB";
  if (b >= 1e3) return one_decimal(b / 1e3) + " kB";
  return std::to_string(bytes) + " B";
}

std::string mean_G(double g) {
  return sbb::format_number(static_cast<double>(static_cast<int64_t>(g * 1e4 + (g < 0 ? -0.5 : 0.5))) / 1e4);
}

}  // namespace

int info_command(const std::string& path, std::ostream& out) {
  if (baselines::is_baseline_file(path)) return baselines::info_command(path, out);
  runfile::RunFile file = runfile::RunFile::open(path);
  const runfile::RunInfo& i = file.info();
  out << path << ": " << file_size(std::filesystem::file_size(path)) << ", run file layout "
      << i.layout_version << ", written by sbb " << i.program_version << "\n";
  out << "experiment: \"" << i.run_name << "\", domain " << i.domain << ", seed " << i.seed;
  const std::string world = file.world_name();
  if (!world.empty()) out << ", world " << world;
  // The effective configuration holds every key, defaults included.
  sbb::Config cfg = sbb::Config::from_string(file.config_text(), path + ":/config/toml");
  sbb::ConfigTable domain = cfg.root().table("domain");
  if (domain.has("plant")) out << ", plant " << domain.string("plant", "");
  if (domain.has("exit")) {
    const std::vector<double> e = domain.numbers("exit", {}, 2);
    out << ", exit (" << sbb::format_number(e[0]) << ", " << sbb::format_number(e[1])
        << ") instead of the maze's";
  }
  out << "\n";

  // The phases, numbered from 1 as `sbb run` numbers them, with the names
  // of their point routines and rewards from the stored configuration.
  std::vector<sbb::ConfigTable> phases = cfg.root().tables("phase");
  int64_t planned = 0;
  for (const sbb::PhaseConfig& p : i.schedule) planned += p.generations;
  out << "phases: " << i.schedule.size() << " (" << planned << " generations)\n";
  for (size_t k = 0; k < i.schedule.size(); ++k) {
    const sbb::PhaseConfig& p = i.schedule[k];
    sbb::ConfigTable* t = k < phases.size() ? &phases[k] : nullptr;
    out << "  " << k + 1 << ": ";
    if (p.level == sbb::PhaseConfig::LevelAction::load) {
      out << "load levels from " << (t ? t->string("from", "?") : "?") << "\n";
      continue;
    }
    out << (p.level == sbb::PhaseConfig::LevelAction::new_level ? "new level" : "continue")
        << ", " << p.generations << " generations, points "
        << (t && t->has("points") ? t->string("points", "") : std::to_string(p.mode.points))
        << ", reward "
        << (t && t->has("reward") ? t->string("reward", "") : std::to_string(p.mode.reward)) << "\n";
  }
  out << "progress: " << i.generations << " of " << planned << " generations";
  if (i.checkpoint_generation >= 0) out << ", checkpoint after generation " << i.checkpoint_generation;
  out << (i.complete ? ", complete" : ", not complete (continue with sbb run --resume " + path + ")")
      << "\n";

  if (i.complete) {
    runfile::ChampionRecord c = file.champion();
    out << "champion: host " << c.host_id << " (level " << c.level << "), validation "
        << c.validation.solved << "/" << c.validation.outcomes.size() << " solved, mean G "
        << mean_G(c.validation.mean_G) << "; test " << c.test.solved << "/"
        << c.test.outcomes.size() << " solved, mean G " << mean_G(c.test.mean_G) << "\n";
    out << "levels stored: " << i.final_levels << "\n";
  }
  // The host ids, for --host of evaluate and replay.
  std::string source;
  const std::vector<sbb::Level> levels = runfile::stored_levels(file, &source);
  if (!levels.empty()) out << "hosts (" << source << "): " << runfile::describe_levels(levels) << "\n";
  const int64_t every =
      cfg.root().table("run").has("log_training_every")
          ? cfg.root().table("run").integer("log_training_every", 0, 0, INT64_MAX)
          : 0;
  out << "logged: " << i.episodes << " episodes, " << i.steps << " steps ("
      << (i.complete ? "the champion's test episodes" : "no test episodes yet")
      << (every > 0 ? ", training episodes every " + std::to_string(every) + " generations"
                    : ", no training episodes")
      << "); evaluation sets: " << i.validation_points << " validation and " << i.test_points
      << " test points, seed " << i.evaluation_seed << "\n";
  return 0;
}

}  // namespace cli

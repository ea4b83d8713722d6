// runfile/minari.cpp: the Minari export.
#include "runfile/minari.h"

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <stdio.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "base/fs.h"
#include "runfile/episode_log.h"
#include "runfile/h5.h"
#include "runfile/layout.h"

namespace runfile {

namespace fs = std::filesystem;

namespace {

// Serialised gymnasium spaces, as minari.serialization writes them: JSON
// text inside a JSON string, formatted as Python's json.dumps formats it
// (", " and ": "; infinite bounds as Infinity, which JSON proper lacks and
// nlohmann would write as null), so they are written out here.
std::string box_space(int dim) {
  std::string low = "[", high = "[";
  for (int i = 0; i < dim; ++i) {
    low += (i ? ", " : "") + std::string("-Infinity");
    high += (i ? ", " : "") + std::string("Infinity");
  }
  return "{\"type\": \"Box\", \"dtype\": \"float64\", \"shape\": [" + std::to_string(dim) +
         "], \"low\": " + low + "], \"high\": " + high + "]}";
}

std::string discrete_space(int n) {
  return "{\"type\": \"Discrete\", \"dtype\": \"int64\", \"start\": 0, \"n\": " + std::to_string(n) +
         "}";
}

// A Minari dataset name part: letters, digits, '_' and '-' only.
std::string id_part(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  return out.empty() ? "run" : out;
}

void write_episode_group(hid_t file, int64_t k, int64_t n, const LoggedEpisode& e, int point_dim) {
  h5::Handle g = h5::create_group(file, "episode_" + std::to_string(k));
  const h5::Storage st{0, kDeflateLevel};
  h5::create(g.id(), "observations", e.observations, static_cast<hsize_t>(e.state_dim), st);
  std::vector<int64_t> actions(e.actions.begin(), e.actions.end());
  h5::create(g.id(), "actions", actions, 0, st);
  h5::create(g.id(), "rewards", e.rewards, 0, st);
  h5::create_bools(g.id(), "terminations", e.terminated, st);
  h5::create_bools(g.id(), "truncations", e.truncated, st);
  const EpisodeInfo& i = e.info;
  h5::set_attr(g.id(), "id", k);
  h5::set_attr(g.id(), "total_steps", i.length);
  h5::set_attr(g.id(), "sbb_episode", n);
  h5::set_attr(g.id(), "sbb_set", kEpisodeSetNames[static_cast<int>(i.set)]);
  h5::set_attr(g.id(), "sbb_generation", i.generation);
  h5::set_attr(g.id(), "sbb_level", static_cast<int64_t>(i.level));
  h5::set_attr(g.id(), "sbb_host_id", i.host_id);
  h5::set_attr(g.id(), "sbb_point_id", i.point.id);
  h5::set_attr(g.id(), "sbb_point",
               std::vector<double>(i.point.v.begin(), i.point.v.begin() + point_dim));
  h5::set_attr(g.id(), "sbb_G", i.outcome.G);
  h5::set_bool_attr(g.id(), "sbb_solved", i.outcome.solved);
}

}  // namespace

namespace {

// The task's names the metadata carries.
struct TaskNames {
  std::vector<std::string> state, action, point;
};

// The episodes of `which` of the run file at `path` into the Minari data
// file `main`, counted in `summary`; the task's names.
TaskNames write_episodes(const std::string& path, const RunInfo& info, const std::string& which,
                         const std::string& main, MinariSummary& summary) {
  TaskNames names;
  h5::Handle in = h5::open_file(path, false);
  h5::Handle task = h5::open_group(in.id(), "task");
  names.state = h5::read_strings(task.id(), "state_names");
  names.action = h5::read_strings(task.id(), "action_names");
  names.point = h5::read_strings(task.id(), "point_names");
  h5::Handle out = h5::create_file(main);
  std::vector<EpisodeSet> sets = episode_sets(in.id());
  EpisodeReader reader(in.id());
  for (size_t n = 0; n < sets.size(); ++n) {
    const bool take = which == "all" || (which == "training" && sets[n] == EpisodeSet::training) ||
                      (which == "test" && sets[n] == EpisodeSet::test);
    if (!take) continue;
    LoggedEpisode e = reader.read(static_cast<int64_t>(n));
    write_episode_group(out.id(), summary.episodes, static_cast<int64_t>(n), e, info.point_dim);
    summary.episodes += 1;
    summary.steps += e.info.length;
  }
  out.close("close " + main);
  return names;
}

// data/metadata.json's content.
nlohmann::ordered_json metadata(const RunFile& file, const std::string& which,
                                const std::string& main, const MinariSummary& summary,
                                const TaskNames& names) {
  const RunInfo& info = file.info();
  const double megabytes = std::round(static_cast<double>(fs::file_size(main)) / 1e5) / 10.0;
  return {
      {"dataset_id", summary.dataset_id},
      {"total_episodes", summary.episodes},
      {"total_steps", summary.steps},
      {"data_format", "hdf5"},
      {"observation_space", box_space(info.state_dim)},
      {"action_space", discrete_space(info.num_actions)},
      {"minari_version", kMinariVersion},
      {"author", kProgramName},
      {"algorithm_name", "SBB (hierarchical Symbiotic Bid-Based GP)"},
      {"description", "Episodes of run \"" + info.run_name + "\" (domain " + info.domain +
                          ", seed " + std::to_string(info.seed) +
                          ") exported by sbb export --minari from " + file.path() +
                          "; episodes: " + which + "."},
      {"dataset_size", megabytes},
      {"requirements", nlohmann::json::array()},
      {"sbb",
       {{"run_file", file.path()},
        {"program_version", info.program_version},
        {"layout_version", info.layout_version},
        {"episodes", which},
        {"observation_names", names.state},
        {"action_names", names.action},
        {"point_names", names.point}}},
  };
}

}  // namespace

MinariSummary export_minari(const RunFile& file, const std::string& dir, const std::string& which) {
  if (which != "all" && which != "training" && which != "test")
    throw std::runtime_error("--episodes must be all, training or test, not \"" + which + "\"");
  std::error_code ec;
  if (fs::exists(fs::symlink_status(dir, ec)))
    throw std::runtime_error(dir + ": exists; the export writes a new folder and never "
                             "overwrites one (choose another DIR)");
  const RunInfo& info = file.info();
  MinariSummary summary;
  // A subset is another dataset: its id says which (issue 14).
  summary.dataset_id = "sbb/" + id_part(info.domain) + "/" + id_part(info.run_name) + "-seed" +
                       std::to_string(info.seed) + (which == "all" ? "" : "-" + which) + "-v0";

  // Build beside DIR, rename into place when complete.
  fs::path target = fs::absolute(fs::path(dir)).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  fs::create_directories(target.parent_path(), ec);
  fs::path tmp;
  try {
    tmp = base::make_temp_folder(target.filename().string() + ".partial-", target.parent_path());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(dir + ": cannot create a folder beside it (" + e.what() + ")");
  }
  try {
    fs::create_directory(tmp / "data");
    const std::string main = (tmp / "data" / "main_data.hdf5").string();
    const TaskNames names = write_episodes(file.path(), info, which, main, summary);
    if (summary.episodes == 0)
      throw std::runtime_error(file.path() + ": no " + (which == "all" ? "" : which + " ") +
                               "episodes are logged; nothing to export");
    std::ofstream meta(tmp / "data" / "metadata.json");
    meta << metadata(file, which, main, summary, names).dump(2) << "\n";
    meta.close();
    if (!meta) throw std::runtime_error("cannot write metadata.json");
    // Into place, never over something that appeared meanwhile.
    if (renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) != 0) {
      const int err = errno;
      if (err == EEXIST || err == ENOTEMPTY)
        throw std::runtime_error(dir + ": appeared while exporting; nothing was overwritten");
      if (fs::exists(target)) throw std::runtime_error(dir + ": exists; nothing was overwritten");
      fs::rename(tmp, target);  // file systems without RENAME_NOREPLACE
    }
  } catch (const h5::Error& e) {
    fs::remove_all(tmp, ec);
    throw std::runtime_error(std::string("export to ") + dir + ": " + e.what());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return summary;
}

}  // namespace runfile

// experiments/cli/evaluate_points.cpp: sbb evaluate on fresh or given points
// (see evaluate_points.h).
#include "experiments/cli/evaluate_points.h"

#include <charconv>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "experiments/runfile/run_file.h"
#include "experiments/runfile/run_setup.h"
#include "sbb/config.h"
#include "sbb/evaluate.h"
#include "sbb/format.h"
#include "sbb/policy.h"

namespace cli {
namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) {
    size_t a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  return out;
}

}  // namespace

std::vector<sbb::Point> fresh_points(const sbb::Task& task, int n, uint64_t seed) {
  return task.evaluation_set(sbb::PointSet::test, n, seed);
}

bool custom_points(const std::string& points) { return points != "validation" && points != "test"; }

std::vector<sbb::Point> read_points_csv(const std::string& path, const sbb::Task& task) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the points file");
  const std::vector<std::string> names = task.point_names();
  std::vector<int> column_of;  // per CSV column: index into names, -1 ignored, -2 the id
  std::vector<sbb::Point> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#')
      continue;
    std::vector<std::string> cells = split_csv(line);
    if (column_of.empty()) {
      std::string expected;
      for (const std::string& s : names) expected += (expected.empty() ? "" : ",") + s;
      bool any = false;
      for (const std::string& c : cells) {
        int k = -1;
        for (size_t i = 0; i < names.size(); ++i)
          if (names[i] == c) k = static_cast<int>(i);
        if (c == "point") k = -2;
        any = any || k >= 0;
        column_of.push_back(k);
      }
      if (!any)
        throw std::runtime_error(path + ":" + std::to_string(n) +
                                 ": expected a header naming the point's values (" + expected +
                                 "), got \"" + line + "\"");
      continue;
    }
    if (cells.size() > column_of.size())
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) +
                               " values, but the header has " + std::to_string(column_of.size()));
    sbb::Point p;
    p.id = static_cast<int64_t>(out.size());
    for (size_t c = 0; c < cells.size(); ++c) {
      if (column_of[c] == -1) continue;
      double v = 0;
      auto [end, ec] = std::from_chars(cells[c].data(), cells[c].data() + cells[c].size(), v);
      if (ec != std::errc() || end != cells[c].data() + cells[c].size())
        throw std::runtime_error(path + ":" + std::to_string(n) + ": column " + std::to_string(c + 1) +
                                 ": expected a number, got \"" + cells[c] + "\"");
      if (column_of[c] == -2) p.id = static_cast<int64_t>(v);
      else p.v[static_cast<size_t>(column_of[c])] = v;
    }
    out.push_back(p);
  }
  if (out.empty()) throw std::runtime_error(path + ": no points in the file");
  return out;
}

int evaluate_points_command(const runfile::EvaluateOptions& o, uint64_t seed, std::ostream& out,
                            std::ostream& err) {
  try {
    runfile::RunFile file = runfile::RunFile::open(o.run_file);
    const runfile::RunInfo& info = file.info();
    std::unique_ptr<runfile::RunSetup> setup = runfile::rebuild_run(file);
    const sbb::Task& task = *setup->task;

    // The points: a count of fresh ones, or a file.
    std::vector<sbb::Point> points;
    std::string what;
    if (!o.points.empty() && o.points.find_first_not_of("0123456789") == std::string::npos) {
      const int64_t n = sbb::parse_integer_option("--points " + o.points, o.points, 1, 10000000);
      points = fresh_points(task, static_cast<int>(n), seed);
      what = std::to_string(n) + " fresh points, seed " + std::to_string(seed);
    } else {
      points = read_points_csv(o.points, task);
      what = std::to_string(points.size()) + " points from " + o.points;
    }

    // The host: by id among the stored levels, default the champion.
    std::string source;
    std::vector<sbb::Level> levels = runfile::stored_levels(file, &source);
    if (levels.empty()) throw std::runtime_error(o.run_file + ": holds no hosts yet (" + source + ")");
    int64_t host_id = o.host_id;
    if (host_id < 0) {
      if (!info.complete)
        throw std::runtime_error(o.run_file + ": the run is not complete, so it has no champion; "
                                 "name a host with --host ID");
      host_id = file.champion().host_id;
    }
    int level = -1, index = -1;
    for (int l = static_cast<int>(levels.size()) - 1; l >= 0 && level < 0; --l)
      for (size_t h = 0; h < levels[static_cast<size_t>(l)].hosts.size(); ++h)
        if (levels[static_cast<size_t>(l)].hosts[h].id == host_id) {
          level = l;
          index = static_cast<int>(h);
          break;
        }
    if (level < 0)
      throw std::runtime_error("host " + std::to_string(host_id) + " is not in " + o.run_file +
                               " (" + source + ")");

    sbb::EpisodePool pool(task, sbb::resolve_threads(o.threads));
    const sbb::Level none;
    const sbb::PolicyGraph graph(levels, none, file.shape());
    const std::vector<sbb::Outcome> results =
        sbb::evaluate_set(graph, level, {index}, points, task.evaluation_mode(), pool)[0];

    const std::vector<std::string> names = task.point_names();
    const std::vector<std::string> reasons = task.end_reasons();
    out << "# " << o.run_file << ": run \"" << info.run_name << "\", domain " << info.domain
        << ", seed " << info.seed << " (" << source << ")\n";
    out << "# host " << host_id << ": level " << level << ", index " << index << "\n";
    out << "# " << what << "\n";
    out << "point";
    for (const std::string& n : names) out << "," << n;
    out << ",solved,G,steps,raw_return,reason\n";
    int solved = 0;
    double sum_G = 0;
    for (size_t p = 0; p < points.size(); ++p) {
      const sbb::Outcome& r = results[p];
      out << points[p].id;
      for (size_t k = 0; k < names.size(); ++k) out << "," << sbb::format_number(points[p].v[k]);
      out << "," << (r.solved ? 1 : 0) << "," << sbb::format_number(r.G) << "," << r.steps << ","
          << sbb::format_number(r.raw_return) << ","
          << (r.reason >= 0 && static_cast<size_t>(r.reason) < reasons.size()
                  ? reasons[static_cast<size_t>(r.reason)]
                  : std::to_string(r.reason))
          << "\n";
      solved += r.solved ? 1 : 0;
      sum_G += r.G;
    }
    out << "# solved " << solved << " of " << points.size() << ", mean G "
        << sbb::format_number(points.empty() ? 0.0 : sum_G / static_cast<double>(points.size()))
        << "\n";
    return runfile::kExitOk;
  } catch (const std::exception& e) {
    err << "sbb evaluate: error: " << e.what() << "\n";
    return runfile::kExitError;
  }
}

}  // namespace cli

// experiments/cli/evaluate_points.cpp: sbb evaluate on fresh or given points
// (see evaluate_points.h).
#include "experiments/cli/evaluate_points.h"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sbb/config.h"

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
  // A count of fresh points, or a file; the rest is sbb evaluate's.
  const runfile::PointSource source = [&](const sbb::Task& task, std::string& what) {
    if (!o.points.empty() && o.points.find_first_not_of("0123456789") == std::string::npos) {
      const int64_t n = sbb::parse_integer_option("--points " + o.points, o.points, 1, 10000000);
      what = std::to_string(n) + " fresh points, seed " + std::to_string(seed);
      return fresh_points(task, static_cast<int>(n), seed);
    }
    std::vector<sbb::Point> points = read_points_csv(o.points, task);
    what = std::to_string(points.size()) + " points from " + o.points;
    return points;
  };
  return runfile::evaluate_command(o, out, err, source);
}

}  // namespace cli

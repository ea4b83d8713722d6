// experiments/cli/evaluate_points.cpp: sbb evaluate on fresh or given points
// (see evaluate_points.h).
#include "experiments/cli/evaluate_points.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "base/config.h"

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

// A point's value `i`, as written in messages.
std::string cells_value(const sbb::Point& p, size_t i) {
  std::ostringstream s;
  s << p.v[i];
  return s.str();
}

}  // namespace

std::vector<sbb::Point> fresh_points(const sbb::Task& task, int n, uint64_t seed) {
  return task.evaluation_set(sbb::PointSet::test, n, seed);
}

bool custom_points(const std::string& points) { return points != "validation" && points != "test"; }

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& s : names) out += (out.empty() ? "" : ",") + s;
  return out;
}

// The result columns of sbb evaluate's own CSV output, ignored in a points
// file so that its rows can be given back.
bool result_column(const std::string& name) {
  for (const char* c : {"solved", "G", "steps", "raw_return", "reason"})
    if (name == c) return true;
  return false;
}

}  // namespace

namespace {

// The header: every point value once, an optional `point` id, and
// evaluate's result columns; nothing else. Per CSV column: the index into
// `names`, -1 ignored (a result column), -2 the id.
std::vector<int> header_columns(const std::vector<std::string>& cells,
                                const std::vector<std::string>& names, const std::string& where,
                                const std::string& line) {
  const std::string expected = joined(names);
  std::vector<int> column_of;
  std::vector<bool> seen(names.size(), false);
  for (size_t c = 0; c < cells.size(); ++c) {
    int k = -3;
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == cells[c]) k = static_cast<int>(i);
    if (cells[c] == "point") k = -2;
    else if (result_column(cells[c])) k = -1;
    if (k == -3)
      throw std::runtime_error(where + ": column " + std::to_string(c + 1) + " \"" + cells[c] +
                               "\" is not a point value: expected a header naming " + expected +
                               " (and optionally point, the id), got \"" + line + "\"");
    if (k >= 0 && seen[static_cast<size_t>(k)])
      throw std::runtime_error(where + ": column " + std::to_string(c + 1) + " \"" + cells[c] +
                               "\" appears twice in the header");
    if (k >= 0) seen[static_cast<size_t>(k)] = true;
    column_of.push_back(k);
  }
  std::vector<std::string> missing;
  for (size_t i = 0; i < names.size(); ++i)
    if (!seen[i]) missing.push_back(names[i]);
  if (!missing.empty())
    throw std::runtime_error(where + ": the header lacks " + joined(missing) +
                             ": every point value is needed (" + expected + "), got \"" +
                             line + "\"");
  return column_of;
}

// The point of one data line (`id`: its default id, the line's index).
sbb::Point point_of_row(const std::vector<std::string>& cells, const std::vector<int>& column_of,
                        const std::vector<std::string>& header, int64_t id,
                        const std::string& where) {
  sbb::Point p;
  p.id = id;
  for (size_t c = 0; c < cells.size(); ++c) {
    if (column_of[c] == -1) continue;
    const std::string column = "column " + std::to_string(c + 1) + " (" + header[c] + ")";
    double v = 0;
    auto [end, ec] = std::from_chars(cells[c].data(), cells[c].data() + cells[c].size(), v);
    if (ec != std::errc() || end != cells[c].data() + cells[c].size())
      throw std::runtime_error(where + ": " + column + ": expected a number, got \"" + cells[c] + "\"");
    if (!std::isfinite(v))
      throw std::runtime_error(where + ": " + column + ": expected a finite number, got \"" +
                               cells[c] + "\"");
    if (column_of[c] == -2) {
      if (v != std::floor(v) || v < 0 || v > 9.0e15)
        throw std::runtime_error(where + ": " + column + ": expected a point id (an integer >= 0), got \"" +
                                 cells[c] + "\"");
      p.id = static_cast<int64_t>(v);
    } else {
      p.v[static_cast<size_t>(column_of[c])] = v;
    }
  }
  return p;
}

}  // namespace

std::vector<sbb::Point> read_points_csv(const std::string& path, const sbb::Task& task) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the points file");
  const std::vector<std::string> names = task.point_names();
  const std::string expected = joined(names);
  std::vector<int> column_of;  // per CSV column: index into names, -1 ignored, -2 the id
  std::vector<std::string> header;
  std::vector<sbb::Point> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = path + ":" + std::to_string(n);
    std::vector<std::string> cells = split_csv(line);
    if (header.empty()) {
      column_of = header_columns(cells, names, where, line);
      header = cells;
      continue;
    }
    if (cells.size() != column_of.size())
      throw std::runtime_error(where + ": " + std::to_string(cells.size()) +
                               " values, but the header has " + std::to_string(column_of.size()) +
                               " columns (" + joined(header) + ")");
    sbb::Point p = point_of_row(cells, column_of, header, static_cast<int64_t>(out.size()), where);
    // The domain's rule for an evaluation start (inside the world, clear of
    // every obstacle or wall): the point itself is kept as given.
    std::string why;
    if (!task.carry_evaluation_point(p, &why)) {
      std::string values;
      for (size_t i = 0; i < names.size(); ++i)
        values += (i ? ", " : "") + names[i] + " " + cells_value(p, i);
      throw std::runtime_error(where + ": the point (" + values + ") is not a valid start: " + why);
    }
    out.push_back(p);
  }
  if (header.empty())
    throw std::runtime_error(path + ": no header: expected one naming " + expected +
                             ", then one point a line");
  if (out.empty()) throw std::runtime_error(path + ": no points in the file");
  return out;
}

runfile::PointSource point_source(const std::string& points, uint64_t seed) {
  return [points, seed](const sbb::Task& task, std::string& what) {
    const size_t digits = points.find_first_not_of("+-0123456789");
    if (!points.empty() && digits == std::string::npos) {
      const int64_t n = sbb::parse_integer_option("--points " + points, points, 1, kMaxFreshPoints);
      what = std::to_string(n) + " fresh points, seed " + std::to_string(seed);
      return fresh_points(task, static_cast<int>(n), seed);
    }
    if (!std::filesystem::is_regular_file(points))
      throw std::runtime_error("--points " + points +
                               ": expected validation, test, a count N of fresh points or a CSV "
                               "file, but there is no file " + points);
    std::vector<sbb::Point> list = read_points_csv(points, task);
    what = std::to_string(list.size()) + " points from " + points;
    return list;
  };
}

runfile::PointSource start_point_source(const std::string& start) {
  return [start](const sbb::Task& task, std::string& what) {
    const std::vector<std::string> names = task.point_names();
    const std::vector<std::string> cells = split_csv(start);
    if (cells.empty() || cells.size() > names.size())
      throw std::runtime_error("--start " + start + ": expected 1 to " + std::to_string(names.size()) +
                               " comma-separated values (" + joined(names) + ")");
    sbb::Point p;
    p.id = 0;
    for (size_t c = 0; c < cells.size(); ++c) {
      double v = 0;
      auto [end, ec] = std::from_chars(cells[c].data(), cells[c].data() + cells[c].size(), v);
      if (ec != std::errc() || end != cells[c].data() + cells[c].size() || !std::isfinite(v))
        throw std::runtime_error("--start " + start + ": value " + std::to_string(c + 1) + " (" +
                                 names[c] + "): expected a finite number, got \"" + cells[c] + "\"");
      p.v[c] = v;
    }
    std::string why;
    std::optional<sbb::Point> q = task.carry_evaluation_point(p, &why);
    if (!q) throw std::runtime_error("--start " + start + ": not a valid start: " + why);
    // Values given stay as given; the rule fills only those left out.
    for (size_t c = 0; c < cells.size(); ++c) q->v[c] = p.v[c];
    what = "the start given with --start";
    return std::vector<sbb::Point>{*q};
  };
}

int evaluate_points_command(const runfile::EvaluateOptions& o, uint64_t seed, std::ostream& out,
                            std::ostream& err) {
  return runfile::evaluate_command(o, out, err, point_source(o.points, seed));
}

}  // namespace cli

// tests/runfile/records_test.cpp: the record declarations
// (records.h): every table of docs/hdf5-layout.md is the one the
// declaration renders (so the docs, and check_layout.py which reads them,
// cannot drift from the code), and a declared table round-trips through
// write/append/read/truncate with every type and width; an attribute
// record (attributes.h) round-trips with every type, stored as h5py reads it.
//
// After changing a record, regenerate the docs' tables with
//   SBB_UPDATE_DOCS=1 build/tests/runfile/runfile_tests --gtest_filter='Records.*'
#include "runfile/records.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/support/run_support.h"

namespace runfile {
namespace {

const std::string kDocs = std::string(SBB_SOURCE_DIR) + "/docs/hdf5-layout.md";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The markdown table after "<!-- columns: NAME -->" (up to the first line
// that does not start with '|'), and where it lies in `text`.
struct Found {
  size_t begin = std::string::npos, end = std::string::npos;
  std::string table;
};
Found find_table(const std::string& text, const std::string& name) {
  Found f;
  const std::string marker = "<!-- columns: " + name + " -->\n";
  const size_t m = text.find(marker);
  if (m == std::string::npos) return f;
  f.begin = m + marker.size();
  size_t at = f.begin;
  while (at < text.size() && text[at] == '|') {
    const size_t nl = text.find('\n', at);
    at = nl == std::string::npos ? text.size() : nl + 1;
  }
  f.end = at;
  f.table = text.substr(f.begin, f.end - f.begin);
  return f;
}

TEST(Records, TheDocsShowEveryTableAsDeclared) {
  std::string text = read_text(kDocs);
  ASSERT_FALSE(text.empty()) << kDocs;
  const bool update = std::getenv("SBB_UPDATE_DOCS") != nullptr;
  for (const DocumentedTable& t : documented_tables()) {
    Found f = find_table(text, t.name);
    ASSERT_NE(f.begin, std::string::npos) << kDocs << ": no <!-- columns: " << t.name << " --> marker";
    if (update) {
      text.replace(f.begin, f.end - f.begin, t.markdown);
      continue;
    }
    EXPECT_EQ(f.table, t.markdown) << kDocs << ": the table of " << t.name
                                   << " differs from records.cpp; rerun with SBB_UPDATE_DOCS=1";
  }
  if (update) std::ofstream(kDocs) << text;
}

TEST(Records, ANewColumnIsOneLine) {
  // The markdown and the names follow the declaration: a column declared
  // here appears in both without another line.
  struct Row {
    int64_t id = 0;
    double x = 0;
  };
  Columns<Row> cols = {
      field<Row>("id", [](auto& r) -> auto& { return r.id; }, "-", "an id"),
      field<Row>("x", [](auto& r) -> auto& { return r.x; }, "m", "a length"),
  };
  EXPECT_EQ(column_names(cols), (std::vector<std::string>{"id", "x"}));
  EXPECT_EQ(markdown(cols),
            "| column | type | unit | meaning |\n|---|---|---|---|\n"
            "| `id` | int64 | - | an id |\n| `x` | float64 | m | a length |\n");
}

TEST(Records, ATableRoundTripsWithEveryTypeAndWidth) {
  testing::TempDir dir;
  h5::Handle f = h5::create_file(dir.file("t.h5"));
  const Shape shape{2, 3, 2};
  std::vector<StepRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    StepRow& r = rows[static_cast<size_t>(i)];
    r.observation = {1.0 * i, -1.0 * i};
    r.raw_state = {0.5, 1.5, 2.5 + i};
    r.action = i;
    r.reward = -0.25 * i;
    r.terminated = i == 2;
    r.path_host = {i, -1};
    r.path_host_id = {int64_t{1} << 40, -1};
    r.path_symbiont = {7, -1};
    r.path_bid = {0.125, std::nan("")};
  }
  create_table(f.id(), step_columns(), shape, {0, 1});
  append_table(f.id(), step_columns(), shape, std::vector<StepRow>(rows.begin(), rows.begin() + 2));
  append_table(f.id(), step_columns(), shape, std::vector<StepRow>(rows.begin() + 2, rows.end()));
  EXPECT_EQ(h5::dims(f.id(), "path_bid").cols, 2u);
  std::vector<StepRow> back = read_table(f.id(), step_columns());
  ASSERT_EQ(back.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].observation, rows[i].observation);
    EXPECT_EQ(back[i].raw_state, rows[i].raw_state);
    EXPECT_EQ(back[i].action, rows[i].action);
    EXPECT_EQ(back[i].reward, rows[i].reward);
    EXPECT_EQ(back[i].terminated, rows[i].terminated);
    EXPECT_EQ(back[i].path_host[0], rows[i].path_host[0]);
    EXPECT_EQ(back[i].path_host_id[0], int64_t{1} << 40);
    EXPECT_EQ(back[i].path_bid[0], 0.125);
    EXPECT_TRUE(std::isnan(back[i].path_bid[1]));
  }
  truncate_table(f.id(), step_columns(), 1);
  EXPECT_EQ(table_rows(f.id(), step_columns()), 1u);
  EXPECT_EQ(h5::dims(f.id(), "observation").rows, 1u);
}

TEST(Records, AnOptionalColumnMayBeAbsent) {
  testing::TempDir dir;
  h5::Handle f = h5::create_file(dir.file("t.h5"));
  Columns<StepRow> without = step_columns();
  without.erase(without.begin());  // no observation
  StepRow r;
  r.raw_state = {1, 2};
  create_table(f.id(), without, Shape{2, 2, 1}, {0, 0});
  append_table(f.id(), without, Shape{2, 2, 1}, std::vector<StepRow>{r});
  std::vector<StepRow> back = read_table(f.id(), step_columns());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back[0].observation.empty());
  EXPECT_EQ(back[0].raw_state, (std::vector<double>{1, 2}));
  // A required column may not be absent.
  Columns<StepRow> needs = step_columns();
  needs[0].optional = false;
  EXPECT_THROW(read_table(f.id(), needs), h5::Error);
}

// A record of every attribute type, one field further in, one behind accessors.
struct Settings {
  bool on = false;
  int32_t count = 0;
  uint64_t seed = 0;
  double rate = 0.0;
  std::string label;
  sbb::Mode mode;
  sbb::Rng rng{1, 1};
};

TEST(Attributes, ARecordRoundTripsWithEveryType) {
  using S = Settings;
  const Attributes<S> attrs = {
      attribute<S>("on", &S::on, "a flag"),
      attribute<S>("count", &S::count, "a count"),
      attribute<S>("seed", &S::seed, "a seed"),
      attribute<S>("rate", &S::rate, "a rate"),
      attribute<S>("label", &S::label, "a name"),
      attribute<S>("mode_reward", [](auto& s) -> auto& { return s.mode.reward; }, "further in"),
      computed_attribute<S, uint64_t>(
          "rng_state", [](const S& s) { return s.rng.state(); },
          [](S& s, uint64_t v) { s.rng.restore(v, s.rng.increment()); }, "behind accessors"),
  };
  testing::TempDir dir;
  h5::Handle f = h5::create_file(dir.file("t.h5"));
  S in;
  in.on = true;
  in.count = -7;
  in.seed = 18446744073709551557ull;  // above INT64_MAX: stored unsigned
  in.rate = 0.1;
  in.label = "pinball";
  in.mode.reward = 2;
  in.rng.restore(123456789, 1);
  write_attributes(f.id(), attrs, in);
  S out;
  read_attributes(f.id(), attrs, out);
  EXPECT_TRUE(out.on);
  EXPECT_EQ(out.count, -7);
  EXPECT_EQ(out.seed, in.seed);
  EXPECT_EQ(out.rate, 0.1);
  EXPECT_EQ(out.label, "pinball");
  EXPECT_EQ(out.mode.reward, 2);
  EXPECT_EQ(out.rng.state(), 123456789u);
  // Stored as the file's other attributes: integers as int64 or uint64, the
  // flag as h5py's bool.
  EXPECT_EQ(h5::attr_int(f.id(), "count"), -7);
  EXPECT_EQ(h5::attr_uint(f.id(), "seed"), in.seed);
  EXPECT_TRUE(h5::attr_bool(f.id(), "on"));
  // A missing attribute is an error, not a default.
  h5::Handle g = h5::create_group(f.id(), "empty");
  EXPECT_THROW(read_attributes(g.id(), attrs, out), h5::Error);
}

}  // namespace
}  // namespace runfile

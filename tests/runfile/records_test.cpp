// tests/runfile/records_test.cpp: the record declarations
// (records.h): every table of docs/hdf5-layout.md is the one the
// declaration renders (so the docs, and check_layout.py which reads them,
// cannot drift from the code), and a declared table round-trips through
// write/append/read/truncate with every type and width, text stored as
// h5::write_strings stores it; the schedule record round-trips, read back
// by h5py too; an attribute record (attributes.h)
// round-trips with every type, stored as h5py reads it.
//
// After changing a record, regenerate the docs' tables with
//   SBB_UPDATE_DOCS=1 build/tests/runfile/runfile_tests --gtest_filter='Records.*'
#include "runfile/records.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/support/run_support.h"
#include "tests/support/shell.h"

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

// A row with a text field.
struct Named {
  int64_t id = 0;
  std::string name;
};

// The HDF5 type and chunk rows of dataset `name` in `loc`.
struct Stored {
  h5::Handle type;
  hsize_t chunk = 0;
};
Stored stored(hid_t loc, const std::string& name) {
  h5::Handle d = h5::open_dataset(loc, name);
  Stored s{h5::Handle(H5Dget_type(d.id()), H5Tclose), 0};
  h5::Handle plist(H5Dget_create_plist(d.id()), H5Pclose);
  H5Pget_chunk(plist.id(), 1, &s.chunk);
  return s;
}

TEST(Records, ATextColumnIsStoredAsWriteStringsStoresIt) {
  using N = Named;
  const Columns<N> cols = {field<N>("id", &N::id, "-", "an id"),
                           field<N>("name", &N::name, "", "a name")};
  EXPECT_EQ(markdown(cols), "| column | type | unit | meaning |\n|---|---|---|---|\n"
                            "| `id` | int64 | - | an id |\n| `name` | string |  | a name |\n");
  testing::TempDir dir;
  h5::Handle f = h5::create_file(dir.file("t.h5"));
  const std::vector<N> rows = {{1, "start_goal"}, {2, ""}, {3, "runs/a-seed1.h5 (ü)"}};
  h5::Handle once = h5::create_group(f.id(), "once");
  write_table(once.id(), cols, Shape{}, rows, h5::Storage{});
  h5::write_strings(once.id(), "by_hand", {"start_goal", "", "runs/a-seed1.h5 (ü)"});
  // The same type and chunks as the hand-written strings, which read back the same.
  const Stored a = stored(once.id(), "name"), b = stored(once.id(), "by_hand");
  EXPECT_GT(H5Tequal(a.type.id(), b.type.id()), 0);
  EXPECT_TRUE(H5Tis_variable_str(a.type.id()) > 0 && H5Tget_cset(a.type.id()) == H5T_CSET_UTF8);
  EXPECT_EQ(a.chunk, b.chunk);
  EXPECT_EQ(h5::read_strings(once.id(), "name"), h5::read_strings(once.id(), "by_hand"));
  // Read through the declaration, a table grown by appends, and rows from the middle.
  h5::Handle grown = h5::create_group(f.id(), "grown");
  create_table(grown.id(), cols, Shape{}, {2, 0});
  append_table(grown.id(), cols, Shape{}, std::vector<N>(rows.begin(), rows.begin() + 2));
  append_table(grown.id(), cols, Shape{}, std::vector<N>(rows.begin() + 2, rows.end()));
  for (hid_t loc : {once.id(), grown.id()}) {
    const std::vector<N> back = read_table(loc, cols);
    ASSERT_EQ(back.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(back[i].id, rows[i].id);
      EXPECT_EQ(back[i].name, rows[i].name);
    }
  }
  TableReader<N> reader(grown.id(), cols);
  ASSERT_EQ(reader.read(2, 1).size(), 1u);
  EXPECT_EQ(reader.read(2, 1)[0].name, rows[2].name);
  EXPECT_THROW(reader.read(2, 2), h5::Error);
  // A text column is one string a row.
  Columns<N> wide = cols;
  wide[1].width = Width::point;
  h5::Handle w = h5::create_group(f.id(), "wide");
  EXPECT_THROW(write_table(w.id(), wide, Shape{}, rows, h5::Storage{}), std::logic_error);
}

// A schedule with every level action and text in every string field.
sbb::RunConfig three_phases() {
  using A = sbb::PhaseConfig::LevelAction;
  sbb::RunConfig rc;
  rc.phases = {{A::new_level, 40, {1, 2}, "start_goal", "distance", "", 0},
               {A::continue_level, 7, {0, 1}, "start", "budget", "", 0},
               {A::load, 0, {0, 0}, "", "", "runs/base-seed3.h5", 2}};
  rc.evaluation = {321, 654, 18446744073709551557ull};
  rc.checkpoint_every = 5;
  rc.log_training_every = 3;
  return rc;
}

TEST(Records, TheScheduleRoundTripsWithEveryLevelAction) {
  const sbb::RunConfig in = three_phases();
  testing::TempDir dir;
  const std::string path = dir.file("t.h5");
  {
    h5::Handle f = h5::create_file(path);
    h5::Handle g = h5::create_group(f.id(), "schedule");
    write_table(g.id(), schedule_columns(), Shape{}, in.phases, h5::Storage{});
    write_attributes(g.id(), schedule_attributes(), in);
    const std::vector<sbb::PhaseConfig> back = read_table(g.id(), schedule_columns());
    ASSERT_EQ(back.size(), 3u);
    for (size_t i = 0; i < 3; ++i) {
      const sbb::PhaseConfig &a = back[i], &b = in.phases[i];
      EXPECT_EQ(a.level, b.level) << i;
      EXPECT_EQ(a.generations, b.generations) << i;
      EXPECT_EQ(a.mode.points, b.mode.points) << i;
      EXPECT_EQ(a.mode.reward, b.mode.reward) << i;
      EXPECT_EQ(a.load_levels, b.load_levels) << i;
      EXPECT_EQ(a.points, b.points) << i;
      EXPECT_EQ(a.reward, b.reward) << i;
      EXPECT_EQ(a.load_from, b.load_from) << i;
      EXPECT_TRUE(a == b) << i;  // and nothing else
    }
    sbb::RunConfig out;
    read_attributes(g.id(), schedule_attributes(), out);
    EXPECT_TRUE(out.evaluation == in.evaluation);
    EXPECT_EQ(out.checkpoint_every, 5);
    EXPECT_EQ(out.log_training_every, 3);
    f.close("close");
  }
  // h5py reads the layout docs/hdf5-layout.md gives: the level an int8 enum
  // of kLevelActionNames, the names strings, the attributes integers.
  const std::string py =
      "import h5py, numpy as np\n"
      "s = h5py.File('" + path + "', 'r')['schedule']\n"
      "print(h5py.check_enum_dtype(s['level'].dtype), s['level'].dtype == np.int8, s['level'][()].tolist())\n"
      "print([s[n].dtype.name for n in ('generations', 'mode_points', 'mode_reward', 'load_levels')])\n"
      "print([list(s[n].asstr()[()]) for n in ('points', 'reward', 'load_from')])\n"
      "print(sorted((k, int(v)) for k, v in s.attrs.items()))\n";
  const std::string script = dir.file("read.py");
  std::ofstream(script) << py;
  const sbb::testing::ShellResult r = sbb::testing::shell("/usr/bin/python3 " + script);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output,
            "{'NEW': 0, 'CONTINUE': 1, 'LOAD': 2} True [0, 1, 2]\n"
            "['int64', 'int32', 'int32', 'int32']\n"
            "[['start_goal', 'start', ''], ['distance', 'budget', ''], ['', '', 'runs/base-seed3.h5']]\n"
            "[('checkpoint_every', 5), ('evaluation_seed', 18446744073709551557), "
            "('log_training_every', 3), ('test', 654), ('validation', 321)]\n");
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

// tests/experiments/cli/main_test.cpp: the `sbb` program as a user meets it:
// help texts, the effective configuration, overrides, and clear errors.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <vector>
#include <cctype>
#include <string>

#include "tests/support/scratch.h"
#include "tests/support/shell.h"

namespace {

using Result = sbb::testing::ShellResult;
using sbb::testing::shell;

Result sbb(const std::string& args) {
  return shell(std::string(SBB_BINARY_DIR) + "/bin/sbb " + args);
}

bool has(const Result& r, const std::string& part) { return r.output.find(part) != std::string::npos; }

// This test's own scratch folder (one per test process: ctest runs each
// test alone), removed at exit.
const std::filesystem::path& scratch() {
  static const sbb::testing::ScratchDir dir("sbb-cli-test");
  return dir.path();
}

// A configuration file in the test's scratch folder.
std::string write_config(const std::string& name, const std::string& text) {
  auto dir = scratch();
  std::filesystem::create_directories(dir);
  auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string temp_path(const std::string& name) {
  auto dir = scratch();
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / name);
  return (dir / name).string();
}

const char* kCorridor = R"([run]
name = "cli"
[domain]
name = "corridor"
[sbb]
psize = 12
pgap = 4
hsize = 12
hgap = 6
[evaluation]
validation = 20
test = 20
[[phase]]
level = "new"
generations = 3
points = "start"
)";

TEST(Cli, HelpListsSubcommandsAndOptions) {
  Result top = sbb("--help");
  EXPECT_EQ(top.code, 0);
  for (const char* s : {"run", "step", "world", "domains"}) EXPECT_TRUE(has(top, s)) << s;
  Result run = sbb("run --help");
  EXPECT_EQ(run.code, 0);
  for (const char* s : {"--config", "--set", "--seed", "--out", "--threads", "--generations",
                        "--quiet", "--dry-run", "default"})
    EXPECT_TRUE(has(run, s)) << s;
  Result step = sbb("step --help");
  for (const char* s : {"--world", "--plant", "--start", "--actions"}) EXPECT_TRUE(has(step, s)) << s;
}

TEST(Cli, DryRunPrintsTheEffectiveConfigurationWithOverrides) {
  std::string cfg = write_config("dry.toml", kCorridor);
  Result r = sbb("run -c " + cfg + " --dry-run --seed 5 --set sbb.omega=7 --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "seed = 5"));
  EXPECT_TRUE(has(r, "omega = 7"));
  EXPECT_TRUE(has(r, "threads = 1"));
  EXPECT_TRUE(has(r, "p_md = 0.7\n"));  // a default, filled in, shortest exact form
  EXPECT_TRUE(has(r, "width = 9"));   // the domain's default
}

TEST(Cli, RunPrintsTheChampionsTestCount) {
  std::string cfg = write_config("run.toml", kCorridor);
  Result r = sbb("run -c " + cfg + " --quiet --out " + temp_path("print.h5"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "champion: host")) << r.output;
  EXPECT_TRUE(has(r, "/20 solved")) << r.output;
}

TEST(Cli, ConfigurationErrorsNameFileLineAndKey) {
  std::string cfg = write_config("bad.toml", std::string(kCorridor) + "colour = 3\n");
  Result r = sbb("run -c " + cfg + " --dry-run");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "bad.toml:17")) << r.output;
  EXPECT_TRUE(has(r, "phase[0].colour: unknown key")) << r.output;

  Result o = sbb("run -c " + write_config("ok.toml", kCorridor) + " --dry-run --set sbb.omega=1");
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(has(o, "--set sbb.omega=1: expected an integer in [2, 10000], got 1")) << o.output;

  std::string bad_domain = kCorridor;
  bad_domain.replace(bad_domain.find("corridor"), 8, "pinbal");
  Result d = sbb("run -c " + write_config("dom.toml", bad_domain) + " --dry-run");
  EXPECT_EQ(d.code, 2);
  EXPECT_TRUE(has(d, "domain.name: unknown domain \"pinbal\"")) << d.output;
  EXPECT_TRUE(has(d, "\"corridor\"")) << d.output;

  Result missing = sbb("run -c /nonexistent.toml");
  EXPECT_NE(missing.code, 0);
  EXPECT_TRUE(has(missing, "/nonexistent.toml")) << missing.output;
}

// Issue 14: bad shorthand values were silently replaced (--seed -3 ran seed
// 1, --threads -2 and --generations -1 were dropped, --generations 0 became
// 1, 2^64 - 1 became 2^63 - 1). They fail as --set fails, naming the option.
TEST(Cli, ShorthandsAreCheckedLikeTheirKeys) {
  std::string cfg = write_config("short.toml", kCorridor);
  const std::pair<const char*, const char*> cases[] = {
      {"--seed -3", "--seed -3: expected an integer in [0, 9223372036854775807], got -3"},
      {"--seed 18446744073709551615", "--seed 18446744073709551615: cannot read"},
      {"--seed 2.5", "--seed 2.5: expected an integer, got 2.5"},
      {"--threads -2", "--threads -2: expected an integer in [0, 1024], got -2"},
      {"--generations -1", "--generations -1: expected an integer in [1, "},
      {"--generations 0", "--generations 0: expected an integer in [1, "},
      {"--set run.seed=-1", "--set run.seed=-1: expected an integer in [0, "},
  };
  for (const auto& [args, message] : cases) {
    Result r = sbb("run -c " + cfg + " --dry-run " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_TRUE(has(r, message)) << args << ": " << r.output;
  }
  Result ok = sbb("run -c " + cfg + " --dry-run --generations 2 --seed 0");
  ASSERT_EQ(ok.code, 0) << ok.output;
  EXPECT_TRUE(has(ok, "generations = 2") && has(ok, "seed = 0")) << ok.output;
}

// Issue 14: `--set foo.bar=1` blamed the file.
TEST(Cli, SetErrorsNameTheArgument) {
  std::string cfg = write_config("set.toml", kCorridor);
  Result r = sbb("run -c " + cfg + " --dry-run --set foo.bar=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "--set foo.bar=1: foo: unknown key (expected one of: ")) << r.output;
  EXPECT_FALSE(has(r, "set.toml")) << r.output;
}

// Issue 14: --out naming a folder: "cannot remove: Directory not empty"
// with --overwrite, an empty folder silently replaced, --resume suggested.
TEST(Cli, OutNamingAFolderIsRefused) {
  std::string cfg = write_config("folder.toml", kCorridor);
  auto dir = scratch() / "a_folder";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* extra : {"", " --overwrite"}) {
    Result r = sbb("run -q -c " + cfg + " --out " + dir.string() + extra);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(has(r, dir.string() + " is a folder, not a run file")) << r.output;
    EXPECT_FALSE(has(r, "--resume")) << r.output;
    EXPECT_TRUE(std::filesystem::is_directory(dir));
  }
  std::ofstream(dir / "keep.txt") << "x";
  Result full = sbb("run -q -c " + cfg + " --out " + dir.string() + " --overwrite");
  EXPECT_EQ(full.code, 2) << full.output;
  EXPECT_TRUE(has(full, "is a folder")) << full.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "keep.txt"));
}

// Issue 14: "--actions: action 2 is 7" (the 2 was a line number).
TEST(Cli, StepActionErrorsNameTheLine) {
  const std::string src = SBB_SOURCE_DIR;
  auto pinball = scratch() / "pinball_actions.txt";
  std::ofstream(pinball) << "2\n# a comment\n7\n";
  Result p = sbb("step --world " + src + "/data/worlds/pinball_hard.maze --start 0.06,0.95 "
                 "--actions - < " + pinball.string());
  EXPECT_EQ(p.code, 2);
  EXPECT_TRUE(has(p, "<stdin>:3: action 7 is not one of 0..4 (0 = +x")) << p.output;
  auto actions = scratch() / "actions.txt";
  std::ofstream(actions) << "0\n1\n3\n";
  Result t = sbb("step --world " + src + "/data/worlds/thesis.truck --start 60,-20,0.5 --actions " +
                 actions.string());
  EXPECT_EQ(t.code, 2);
  EXPECT_TRUE(has(t, actions.string() + ":3: action 3 is not one of 0..2 (0 steers 0 degrees, "
                     "1 steers 30 degrees")) << t.output;
}

// Issue 14: a copied configuration said "cannot open the maze file" without
// the path it tried; a maze given as a truck world was "not valid TOML".
TEST(Cli, WorldFileErrorsSayWhatWasTried) {
  std::string maze_cfg = write_config("copied.toml", std::string(kCorridor).replace(
      std::string(kCorridor).find("name = \"corridor\""), 17,
      "name = \"pinball\"\nworld = \"../../no-such-data/worlds/pinball_hard.maze\""));
  Result r = sbb("run -c " + maze_cfg + " --dry-run");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r, "domain.world: cannot find the maze file \"../../no-such-data/worlds/pinball_hard.maze\": tried "))
      << r.output;
  EXPECT_TRUE(has(r, "(from the working directory)")) << r.output;
  Result m = sbb("world check " + std::string(SBB_SOURCE_DIR) +
                 "/data/worlds/pinball_hard.maze --domain truck");
  EXPECT_EQ(m.code, 2);
  EXPECT_TRUE(has(m, "this is a pinball maze, not a truck world")) << m.output;
  // And the reverse: a truck world given to the pinball domain.
  Result t = sbb("world check " + std::string(SBB_SOURCE_DIR) +
                 "/data/worlds/thesis.truck --domain pinball");
  EXPECT_EQ(t.code, 2);
  EXPECT_TRUE(has(t, "this looks like a truck world, not a pinball maze")) << t.output;
}

// Issue 14: configuration.md promised 1000 validation and test points for
// the truck; a minimal truck configuration got 500.
TEST(Cli, TruckEvaluationSetsDefaultToTheThesissThousand) {
  std::string cfg = write_config("truck_min.toml",
                                 "[domain]\nname = \"truck\"\nworld = \"" + std::string(SBB_SOURCE_DIR) +
                                     "/data/worlds/thesis.truck\"\n[[phase]]\npoints = \"start\"\n");
  Result r = sbb("run -c " + cfg + " --dry-run");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "validation = 1000")) << r.output;
  EXPECT_TRUE(has(r, "test = 1000")) << r.output;
}

TEST(Cli, HelpAllListsEveryOptionWithItsDefault) {
  Result r = sbb("--help-all");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"--generations", "--episode", "--minari", "--world", "--points"})
    EXPECT_TRUE(has(r, s)) << s << "\n" << r.output;
}

// The summary lines (champion, test) of a run's output.
std::string summary(const std::string& output) {
  std::string out;
  size_t p = output.find("champion:");
  if (p == std::string::npos) return "(no summary)";
  size_t q = output.find("\n", output.find("test:", p));
  return output.substr(p, q - p);
}


TEST(Cli, RunFileIsNeverOverwritten) {
  std::string cfg = write_config("once.toml", kCorridor);
  std::string out = temp_path("once.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  auto size = std::filesystem::file_size(out);
  Result again = sbb("run -q -c " + cfg + " --out " + out);
  EXPECT_EQ(again.code, 2);
  EXPECT_TRUE(has(again, "exists")) << again.output;
  // Issue 20: a complete run is not told to --resume (which refuses it).
  EXPECT_TRUE(has(again, "holds a complete run (nothing to resume)")) << again.output;
  EXPECT_FALSE(has(again, "--resume")) << again.output;
  EXPECT_EQ(std::filesystem::file_size(out), size);
  // Unless asked to: --overwrite replaces it with a new run (another seed).
  Result replaced = sbb("run -q -c " + cfg + " --out " + out + " --overwrite --seed 9");
  EXPECT_EQ(replaced.code, 0) << replaced.output;
  EXPECT_TRUE(has(sbb("evaluate " + out), "# solved")) ;
  // The stored champion is evaluated again and replayed bit for bit.
  Result eval = sbb("evaluate " + out + " --points test");
  EXPECT_EQ(eval.code, 0) << eval.output;
  EXPECT_TRUE(has(eval, "matches the stored champion test results: yes")) << eval.output;
  Result replay = sbb("replay " + out + " --episode 0 --policy");
  EXPECT_EQ(replay.code, 0) << replay.output;
  EXPECT_TRUE(has(replay, "reproduced bit for bit")) << replay.output;
  // A complete run cannot be resumed.
  Result resume = sbb("run --resume " + out);
  EXPECT_EQ(resume.code, 2);
  EXPECT_TRUE(has(resume, "complete")) << resume.output;
}

// Issue 14: `sbb info RUN.h5`, a one-screen summary; its champion line
// agrees with what the run itself printed.
TEST(Cli, InfoSummarisesARunFile) {
  std::string cfg = write_config("info.toml", kCorridor);
  std::string out = temp_path("info.h5");
  Result run = sbb("run -q -c " + cfg + " --out " + out);
  ASSERT_EQ(run.code, 0) << run.output;
  Result info = sbb("info " + out);
  ASSERT_EQ(info.code, 0) << info.output;
  for (const char* s : {"experiment: \"cli\", domain corridor, seed 1",
                        "phases: 1 (3 generations)",
                        "  1: new level, 3 generations, points start, reward efficiency",
                        "hosts (final levels): level 0: ",
                        "progress: 3 of 3 generations", "complete",
                        "logged: 20 episodes", "20 validation and 20 test points"})
    EXPECT_TRUE(has(info, s)) << s << "\n" << info.output;
  // "champion: host 17 (level 0), validation 12/20 solved" from the run.
  const std::string printed = run.output.substr(run.output.find("champion: host"));
  const std::string head = printed.substr(0, printed.find(", mean G"));
  EXPECT_TRUE(has(info, head)) << head << "\n" << info.output;
  Result bad = sbb("info " + cfg);
  EXPECT_EQ(bad.code, 2) << bad.output;
  // Issue 20: the champion is among the host ids info lists.
  const size_t at = run.output.find("champion: host ") + 15;
  const std::string champion_id = run.output.substr(at, run.output.find(' ', at) - at);
  const std::string hosts = info.output.substr(info.output.find("hosts (final levels)"));
  EXPECT_TRUE(std::regex_search(hosts.substr(0, hosts.find('\n')),
                                std::regex("(ids |, |-)" + champion_id + "(,|-|;|$)")))
      << champion_id << "\n" << hosts;
}

// Issue 20: info names the plant and an exit that replaces the maze's.
TEST(Cli, InfoNamesThePlantAndAnExitOverride) {
  const std::string worlds = std::string(SBB_SOURCE_DIR) + "/data/worlds/";
  std::string cfg = write_config("info-pinball.toml",
                                 "[run]\nname = \"pinball-info\"\nthreads = 2\n[domain]\n"
                                 "name = \"pinball\"\nworld = \"" + worlds + "pinball_simple.maze\"\n"
                                 "plant = \"reference\"\nexit = [0.8, 0.8]\n"
                                 "[sbb]\npsize = 6\npgap = 2\nhsize = 6\n"
                                 "hgap = 3\n[evaluation]\nvalidation = 4\ntest = 4\n[[phase]]\n"
                                 "level = \"new\"\ngenerations = 1\npoints = \"start\"\n");
  std::string out = temp_path("info-pinball.h5");
  Result run = sbb("run -q -c " + cfg + " --out " + out);
  ASSERT_EQ(run.code, 0) << run.output;
  Result info = sbb("info " + out);
  ASSERT_EQ(info.code, 0) << info.output;
  EXPECT_TRUE(has(info, ", plant reference, exit (0.8, 0.8) instead of the maze's")) << info.output;
}

// Issue 14: the Minari export of a subset had the dataset_id of the whole.
TEST(Cli, MinariSubsetHasItsOwnDatasetId) {
  std::string cfg = write_config("minari.toml", kCorridor);
  std::string out = temp_path("minari.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  auto dir = scratch();
  std::filesystem::remove_all(dir / "m_all");
  std::filesystem::remove_all(dir / "m_test");
  Result all = sbb("export --minari " + out + " " + (dir / "m_all").string());
  Result test = sbb("export --minari " + out + " " + (dir / "m_test").string() + " --episodes test");
  ASSERT_EQ(all.code, 0) << all.output;
  ASSERT_EQ(test.code, 0) << test.output;
  EXPECT_TRUE(has(all, "as Minari dataset sbb/corridor/cli-seed1-v0")) << all.output;
  EXPECT_TRUE(has(test, "as Minari dataset sbb/corridor/cli-seed1-test-v0")) << test.output;
  std::ifstream meta(dir / "m_test" / "data" / "metadata.json");
  std::string text((std::istreambuf_iterator<char>(meta)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"dataset_id\": \"sbb/corridor/cli-seed1-test-v0\""), std::string::npos) << text;
}

// Issue 14: `sbb evaluate --points FILE.csv` (own points) and `--points N`
// (fresh starts from a seed). The test set's rows, written back as a points
// file, give the test set's results; N fresh points depend on the seed only.
TEST(Cli, EvaluateOnOwnAndFreshPoints) {
  std::string cfg = write_config("points.toml", kCorridor);
  std::string out = temp_path("points.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  Result test = sbb("evaluate " + out + " --points test");
  ASSERT_EQ(test.code, 0) << test.output;
  // The CSV rows: "point,x,y,gx,gy,solved,G,steps,raw_return,reason".
  std::string rows = test.output.substr(test.output.find("point,x,y"));
  rows = rows.substr(0, rows.find("# solved"));
  auto file = scratch() / "points.csv";
  std::ofstream(file) << "# the test set, as a points file\n" << rows;
  Result own = sbb("evaluate " + out + " --points " + file.string());
  ASSERT_EQ(own.code, 0) << own.output;
  std::string own_rows = own.output.substr(own.output.find("point,x,y"));
  EXPECT_EQ(own_rows.substr(0, own_rows.find("# solved")), rows);
  EXPECT_EQ(own.output.substr(own.output.find("# solved"), 30),
            test.output.substr(test.output.find("# solved"), 30));

  Result a = sbb("evaluate " + out + " --points 7 --seed 5");
  Result b = sbb("evaluate " + out + " --points 7 --seed 5");
  Result c = sbb("evaluate " + out + " --points 7 --seed 6");
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_TRUE(has(a, "# 7 fresh points, seed 5")) << a.output;
  EXPECT_EQ(a.output, b.output);
  EXPECT_NE(a.output.substr(a.output.find("point,")), c.output.substr(c.output.find("point,")));
  EXPECT_TRUE(has(a, "# solved ")) << a.output;

  std::ofstream(file) << "x,y,gx,gy\n1,2,3,4\n1,2,three,4\n";
  Result bad = sbb("evaluate " + out + " --points " + file.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(has(bad, file.string() + ":3: column 3 (gx): expected a number, got \"three\"")) << bad.output;
  Result zero = sbb("evaluate " + out + " --points 0");
  EXPECT_EQ(zero.code, 2);
  EXPECT_TRUE(has(zero, "--points 0: expected an integer in [1, ")) << zero.output;
}

// The CSV rows of an evaluate output: from its header line `header` to the
// first line that does not start with a digit.
std::vector<std::string> csv_rows(const std::string& output, const std::string& header) {
  std::vector<std::string> rows;
  size_t p = output.find(header + "\n");
  if (p == std::string::npos) return rows;
  std::istringstream in(output.substr(p + header.size() + 1));
  for (std::string line; std::getline(in, line) && !line.empty() && std::isdigit(line[0]);)
    rows.push_back(line);
  return rows;
}

// Issue 20, bugs 3-5: `sbb evaluate`'s points files are checked value by
// value, and its integer options by their keys' rules.
TEST(Cli, EvaluateChecksPointsFilesAndIntegerOptions) {
  std::string cfg = write_config("checks.toml", kCorridor);
  std::string out = temp_path("checks.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  auto file = scratch() / "checks.csv";
  struct Case {
    std::string csv, expected;
  };
  const std::string f = file.string();
  for (const Case& c : std::vector<Case>{
           {"x,y\n1,2\n", f + ":1: the header lacks gx,gy: every point value is needed (x,y,gx,gy)"},
           {"x,y,gx,gy,speed\n1,2,3,4,5\n", f + ":1: column 5 \"speed\" is not a point value"},
           {"x,y,x,gx,gy\n1,2,3,4,5\n", f + ":1: column 3 \"x\" appears twice"},
           {"x,y,gx,gy\n1,2,3,4\n1,nan,3,4\n", f + ":3: column 2 (y): expected a finite number, got \"nan\""},
           {"x,y,gx,gy\n# a comment\n1,2,3\n", f + ":3: 3 values, but the header has 4 columns (x,y,gx,gy)"},
           {"point,x,y,gx,gy\n-1,1,2,3,4\n", f + ":2: column 1 (point): expected a point id"},
           {"# only a comment\n", f + ": no header"},
       }) {
    std::ofstream(file) << c.csv;
    Result r = sbb("evaluate " + out + " --points " + f);
    EXPECT_EQ(r.code, 2) << c.csv << r.output;
    EXPECT_TRUE(has(r, "error: " + c.expected)) << c.csv << "\n" << r.output;
  }
  // Neither a set, nor a count, nor a file.
  Result typo = sbb("evaluate " + out + " --points tset");
  EXPECT_EQ(typo.code, 2);
  EXPECT_TRUE(has(typo, "--points tset: expected validation, test, a count N of fresh points or a "
                        "CSV file, but there is no file tset")) << typo.output;
  Result negative = sbb("evaluate " + out + " --points -5");
  EXPECT_EQ(negative.code, 2);
  EXPECT_TRUE(has(negative, "--points -5: expected an integer in [1, ")) << negative.output;
  // The integer options: the rules of run.threads and run.seed.
  for (const std::string& bad : {std::string("--threads -5"), std::string("--threads 100000"),
                                 std::string("--seed -1"), std::string("--host -3"),
                                 std::string("--threads two")}) {
    Result r = sbb("evaluate " + out + " --points 3 " + bad);
    EXPECT_EQ(r.code, 2) << bad << "\n" << r.output;
    EXPECT_TRUE(has(r, "error: " + bad + ": expected an integer")) << bad << "\n" << r.output;
  }
  Result ok = sbb("evaluate " + out + " --points 3 --threads 1 --seed 0");
  EXPECT_EQ(ok.code, 0) << ok.output;
}

// Out of the world: pinball's rule for a start (inside the unit square,
// clear of the obstacles).
TEST(Cli, EvaluateRefusesPointsOutsideTheWorld) {
  const std::string worlds = std::string(SBB_SOURCE_DIR) + "/data/worlds/";
  std::string cfg = write_config("outside.toml",
                                 "[run]\nname = \"pinball-outside\"\nthreads = 2\n[domain]\n"
                                 "name = \"pinball\"\nworld = \"" + worlds + "pinball_simple.maze\"\n"
                                 "[sbb]\npsize = 6\npgap = 2\nhsize = 6\n"
                                 "hgap = 3\n[evaluation]\nvalidation = 4\ntest = 4\n[[phase]]\n"
                                 "level = \"new\"\ngenerations = 1\npoints = \"start\"\n");
  std::string out = temp_path("outside.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  auto file = scratch() / "outside.csv";
  std::ofstream(file) << "x,y,exit_x,exit_y\n1.5,0.5,0.5,0.5\n";
  Result r = sbb("evaluate " + out + " --points " + file.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(has(r, file.string() + ":2: the point (x 1.5, y 0.5, exit_x 0.5, exit_y 0.5) is not a "
                     "valid start: not a valid start on ")) << r.output;
  EXPECT_TRUE(has(r, "pinball_simple.maze (the ball must lie in the unit square")) << r.output;
}

const char* kSarsaCorridor = R"([run]
name = "cli-sarsa"
seed = 5
threads = 2
[learner]
kind = "sarsa"
[domain]
name = "corridor"
width = 5
height = 5
max_steps = 30
[sarsa]
basis = "tiles"
tilings = 1
tiles = [5, 5, 1, 1]
lo = [-0.5, -0.5, -5.0, -5.0]
hi = [4.5, 4.5, 5.0, 5.0]
memory = 4096
alpha = 0.5
epsilon = 0.1
reward = "step_cost"
episodes = 50
[evaluation]
validation = 30
test = 40
seed = 9
)";

// Issue 20 bug 2: a baseline's evaluate honours --points N and FILE.csv.
// N fresh points from the run's own [evaluation] seed are its test set
// (the same routine draws both), and a points file holding the test set's
// points (read from an SBB run on the same world) gives the test rows.
TEST(Cli, BaselineEvaluateHonoursFreshAndFilePoints) {
  std::string cfg = write_config("sarsa.toml", kSarsaCorridor);
  std::string out = temp_path("sarsa.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  Result test = sbb("evaluate " + out + " --points test");
  ASSERT_EQ(test.code, 0) << test.output;
  const std::vector<std::string> test_rows = csv_rows(test.output, "point,G,solved,steps,reason");
  ASSERT_EQ(test_rows.size(), 40u) << test.output;

  Result ten = sbb("evaluate " + out + " --points 10 --seed 3");
  ASSERT_EQ(ten.code, 0) << ten.output;
  EXPECT_EQ(csv_rows(ten.output, "point,G,solved,steps,reason").size(), 10u) << ten.output;
  EXPECT_TRUE(has(ten, "# 10 fresh points, seed 3")) << ten.output;
  EXPECT_FALSE(has(ten, "reproduced the stored")) << ten.output;
  Result own_seed = sbb("evaluate " + out + " --points 40 --seed 9");
  ASSERT_EQ(own_seed.code, 0) << own_seed.output;
  EXPECT_EQ(csv_rows(own_seed.output, "point,G,solved,steps,reason"), test_rows);

  // The test set's points, from an SBB run of the same world and sets.
  std::string sbb_text = kCorridor;
  sbb_text.replace(sbb_text.find("[evaluation]"), 12,
                   "[evaluation]\nseed = 9");
  sbb_text.replace(sbb_text.find("test = 20"), 9, "test = 40");
  sbb_text.replace(sbb_text.find("name = \"corridor\""), 17,
                   "name = \"corridor\"\nwidth = 5\nheight = 5\nmax_steps = 30");
  std::string sbb_cfg = write_config("same-world.toml", sbb_text);
  std::string sbb_out = temp_path("same-world.h5");
  ASSERT_EQ(sbb("run -q -c " + sbb_cfg + " --out " + sbb_out).code, 0);
  Result points = sbb("evaluate " + sbb_out + " --points test");
  ASSERT_EQ(points.code, 0) << points.output;
  std::ofstream csv(scratch() / "sarsa-points.csv");
  csv << "point,x,y,gx,gy,solved,G,steps,raw_return,reason\n";
  for (const std::string& row : csv_rows(points.output, "point,x,y,gx,gy,solved,G,steps,raw_return,reason"))
    csv << row << "\n";
  csv.close();
  Result from_file = sbb("evaluate " + out + " --points " + (scratch() / "sarsa-points.csv").string());
  ASSERT_EQ(from_file.code, 0) << from_file.output;
  EXPECT_TRUE(has(from_file, "# 40 points from ")) << from_file.output;
  EXPECT_EQ(csv_rows(from_file.output, "point,G,solved,steps,reason"), test_rows);
  EXPECT_FALSE(has(from_file, "reproduced the stored")) << from_file.output;
}

// Issue 20, a researcher's wish: the champion from a start of one's own,
// drawn. The start's row equals the same point given as a points file
// (pinball's exit filled in as the maze's, read here from the world file).
TEST(Cli, EvaluateFromAChosenStartAndDrawIt) {
  const std::string worlds = std::string(SBB_SOURCE_DIR) + "/data/worlds/";
  std::string cfg = write_config("start.toml",
                                 "[run]\nname = \"pinball-start\"\nthreads = 2\n[domain]\n"
                                 "name = \"pinball\"\nworld = \"" + worlds + "pinball_simple.maze\"\n"
                                 "[sbb]\npsize = 6\npgap = 2\nhsize = 6\n"
                                 "hgap = 3\n[evaluation]\nvalidation = 4\ntest = 4\n[[phase]]\n"
                                 "level = \"new\"\ngenerations = 1\npoints = \"start\"\n");
  std::string out = temp_path("start.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  std::string png = temp_path("path.png");
  Result r = sbb("evaluate " + out + " --start 0.2,0.9 --draw " + png);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "wrote " + png)) << r.output;
  std::ifstream image(png, std::ios::binary);
  char magic[4] = {};
  image.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::ifstream maze(worlds + "pinball_simple.maze");
  std::string exit_x, exit_y;
  for (std::string word; maze >> word;)
    if (word == "target") maze >> exit_x >> exit_y;
  ASSERT_FALSE(exit_x.empty());
  auto csv = scratch() / "start.csv";
  std::ofstream(csv) << "x,y,exit_x,exit_y\n0.2,0.9," << exit_x << "," << exit_y << "\n";
  Result same = sbb("evaluate " + out + " --points " + csv.string());
  ASSERT_EQ(same.code, 0) << same.output;
  const std::string header = "point,x,y,exit_x,exit_y,solved,G,steps,raw_return,reason";
  ASSERT_EQ(csv_rows(r.output, header).size(), 1u) << r.output;
  EXPECT_EQ(csv_rows(r.output, header), csv_rows(same.output, header));

  Result wall = sbb("evaluate " + out + " --start 1.5,0.5");
  EXPECT_EQ(wall.code, 2);
  EXPECT_TRUE(has(wall, "--start 1.5,0.5: not a valid start")) << wall.output;

  // --log: two starts' episodes gathered in one scratch log, read back with
  // h5py (another reader): their rows, steps and starting observations are
  // the evaluations' (the CSV's steps; the start's x, y).
  const std::string log = temp_path("chosen.h5");
  Result first = sbb("evaluate " + out + " --start 0.2,0.9 --log " + log);
  ASSERT_EQ(first.code, 0) << first.output;
  EXPECT_TRUE(has(first, "added the episode to " + log + " (episode 0; 1 in it)")) << first.output;
  Result second = sbb("evaluate " + out + " --start 0.15,0.8 --log " + log);
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_TRUE(has(second, "(episode 1; 2 in it)")) << second.output;
  auto steps_of = [&](const Result& r) {
    const std::vector<std::string> rows = csv_rows(r.output, header);
    if (rows.size() != 1) return std::string("?");
    std::vector<std::string> cells;
    std::stringstream ss(rows[0]);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    return cells.size() > 7 ? cells[7] : std::string("?");
  };
  const Result read = shell(
      "/usr/bin/python3 -c \"import h5py; f = h5py.File('" + log + "', 'r'); e = f['episodes']; "
      "o = f['steps/observation']; print('of', f.attrs['episodes_of']); "
      "print('episodes', e['length'].shape[0]); "
      "[print('episode', k, int(e['length'][k]), round(float(o[int(e['start'][k])][0]), 6), "
      "round(float(o[int(e['start'][k])][1]), 6)) for k in range(e['length'].shape[0])]\"");
  ASSERT_EQ(read.code, 0) << read.output;
  EXPECT_TRUE(has(read, "of " + out)) << read.output;
  EXPECT_TRUE(has(read, "episodes 2\n")) << read.output;
  EXPECT_TRUE(has(read, "episode 0 " + steps_of(first) + " 0.2 0.9\n")) << read.output;
  EXPECT_TRUE(has(read, "episode 1 " + steps_of(second) + " 0.15 0.8\n")) << read.output;
  // Not a log of --log (the run file itself), or without --start: refused,
  // and the run file is left as it was.
  const auto size = std::filesystem::file_size(out);
  Result onto_run = sbb("evaluate " + out + " --start 0.2,0.9 --log " + out);
  EXPECT_EQ(onto_run.code, 2);
  EXPECT_TRUE(has(onto_run, out + ": not an episode log made by --log")) << onto_run.output;
  EXPECT_EQ(std::filesystem::file_size(out), size);
  EXPECT_EQ(sbb("info " + out).code, 0);
  Result no_start = sbb("evaluate " + out + " --log " + log);
  EXPECT_EQ(no_start.code, 2);
  EXPECT_TRUE(has(no_start, "give it with --start")) << no_start.output;
  // Many points: a map of the starts (researcher feature 3).
  std::string map = temp_path("map.svg");
  Result many = sbb("evaluate " + out + " --points test --draw " + map);
  ASSERT_EQ(many.code, 0) << many.output;
  std::ifstream svg(map);
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  Result bad = sbb("evaluate " + out + " --points test --draw " + temp_path("map.jpg"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(has(bad, "expected an .png or .svg file name")) << bad.output;
}

// Issue 11 section 3: `sbb evaluate --plant NAME --world FILE [--json]`
// reaches runfile::evaluate_command (tested there against independent
// evaluations); here the options, the help and the errors as a user meets them.
TEST(Cli, EvaluateUnderAnotherPlantOrWorld) {
  Result help = sbb("evaluate --help");
  for (const char* s : {"--plant", "--world", "--json", "Transfer between plants and worlds",
                        "sbb evaluate run.h5 --plant box2d"})
    EXPECT_TRUE(has(help, s)) << s << "\n" << help.output;

  const std::string worlds = std::string(SBB_SOURCE_DIR) + "/data/worlds/";
  std::string cfg = write_config("transfer.toml",
                                 "[run]\nname = \"pinball-transfer\"\nthreads = 2\n[domain]\n"
                                 "name = \"pinball\"\nworld = \"" + worlds + "pinball_hard.maze\"\n"
                                 "plant = \"reference\"\n[sbb]\npsize = 6\npgap = 2\nhsize = 6\n"
                                 "hgap = 3\n[evaluation]\nvalidation = 4\ntest = 8\n[[phase]]\n"
                                 "level = \"new\"\ngenerations = 1\npoints = \"start\"\n");
  std::string out = temp_path("transfer.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  Result box2d = sbb("evaluate " + out + " --plant box2d --world " + worlds + "pinball_simple.maze" +
                     " --points 6");
  ASSERT_EQ(box2d.code, 0) << box2d.output;
  EXPECT_TRUE(has(box2d, "# evolved on plant reference, world pinball_hard.maze; evaluated on "
                         "plant box2d, world pinball_simple.maze (a transfer)")) << box2d.output;
  EXPECT_TRUE(has(box2d, " of 6, mean G")) << box2d.output;
  Result json = sbb("evaluate " + out + " --plant reference --json");
  ASSERT_EQ(json.code, 0) << json.output;
  EXPECT_TRUE(has(json, "\"transfer\": false")) << json.output;
  EXPECT_TRUE(has(json, "\"matches_stored\": true")) << json.output;

  Result plant = sbb("evaluate " + out + " --plant bullet");
  EXPECT_EQ(plant.code, 2);
  EXPECT_TRUE(has(plant, "--plant bullet: expected one of \"reference\", \"box2d\"")) << plant.output;
  Result world = sbb("evaluate " + out + " --world " + worlds + "thesis.truck");
  EXPECT_EQ(world.code, 2);
  EXPECT_TRUE(has(world, "a truck world, but the run is of domain pinball")) << world.output;
}

TEST(Cli, InterruptedRunResumesToTheUninterruptedResult) {
  std::string text = kCorridor;
  text.replace(text.find("generations = 3"), 15, "generations = 300");
  std::string cfg = write_config("long.toml", text);
  std::string whole = temp_path("whole.h5"), cut = temp_path("cut.h5");
  Result uninterrupted = sbb("run -q -c " + cfg + " --out " + whole);
  ASSERT_EQ(uninterrupted.code, 0) << uninterrupted.output;

  // Start the same run, interrupt it with SIGINT once its file exists.
  pid_t pid = fork();
  if (pid == 0) {
    std::string bin = std::string(SBB_BINARY_DIR) + "/bin/sbb";
    int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(bin.c_str(), bin.c_str(), "run", "-q", "-c", cfg.c_str(), "--out", cut.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 400 && !std::filesystem::exists(cut); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 130) {
    Result resumed = sbb("run -q --resume " + cut);
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    EXPECT_EQ(summary(resumed.output), summary(uninterrupted.output));
  } else {
    // The run ended before the signal arrived: nothing to resume, but the
    // result must still be the same.
    EXPECT_EQ(WEXITSTATUS(status), 0);
    GTEST_SKIP() << "the run finished before SIGINT; resume not exercised";
  }
  Result eval_whole = sbb("evaluate " + whole), eval_cut = sbb("evaluate " + cut);
  EXPECT_EQ(eval_whole.output.substr(eval_whole.output.find("# solved")),
            eval_cut.output.substr(eval_cut.output.find("# solved")));
}

// Issue 20, "confusing errors": each said as every error is (`sbb: error:`,
// exit 2), naming what was meant.
TEST(Cli, UsageErrorsAreSaidLikeEveryOtherError) {
  Result unknown = sbb("frobnicate");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_TRUE(has(unknown, "sbb: error: unknown subcommand \"frobnicate\" (expected one of: run, "))
      << unknown.output;
  Result option = sbb("run --bogus");
  EXPECT_EQ(option.code, 2);
  EXPECT_EQ(option.output.rfind("sbb: error: ", 0), 0u) << option.output;
  EXPECT_TRUE(has(option, "--bogus")) << option.output;
  EXPECT_TRUE(has(option, "(see sbb run --help)")) << option.output;
  // --help-all lists the options of `world check` and `world draw` too.
  Result all = sbb("--help-all");
  EXPECT_EQ(all.code, 0);
  EXPECT_TRUE(has(all, "world draw")) << all.output;
  EXPECT_TRUE(has(all, "Output image, .png or .svg")) << all.output;

  std::string cfg = write_config("errors.toml", kCorridor);
  std::string out = temp_path("errors.h5");
  ASSERT_EQ(sbb("run -q -c " + cfg + " --out " + out).code, 0);
  Result no_format = sbb("export " + out + " " + (scratch() / "export-dir").string());
  EXPECT_EQ(no_format.code, 2);
  EXPECT_TRUE(has(no_format, "sbb: error: sbb export needs --minari")) << no_format.output;

  // An unknown host: the ids the file holds, as ranges, the champion among them.
  Result champion = sbb("evaluate " + out);
  const size_t at = champion.output.find("# host ");
  ASSERT_NE(at, std::string::npos) << champion.output;
  const long long champion_id = std::stoll(champion.output.substr(at + 7));
  Result host = sbb("evaluate " + out + " --host 987654321");
  EXPECT_EQ(host.code, 2);
  const size_t ids = host.output.find("hosts, ids ");
  ASSERT_NE(ids, std::string::npos) << host.output;
  EXPECT_FALSE(has(host, "..")) << host.output;  // "0..40" named ids that are not there
  std::string list = host.output.substr(ids + 11);
  list = list.substr(0, list.find_first_of(";)"));
  bool listed = false;
  std::stringstream ranges(list);
  for (std::string r; std::getline(ranges, r, ',');) {
    const size_t dash = r.find('-');
    const long long lo = std::stoll(r), hi = dash == std::string::npos ? lo : std::stoll(r.substr(dash + 1));
    listed = listed || (lo <= champion_id && champion_id <= hi);
  }
  EXPECT_TRUE(listed) << champion_id << " not in " << list;

  // A load phase's missing `from`: both places a relative one is read from.
  std::filesystem::create_directories(scratch() / "sub");
  const std::string load = write_config("sub/load.toml",
                                        "[run]\nname = \"load\"\n[domain]\nname = \"corridor\"\n"
                                        "[[phase]]\nlevel = \"load\"\nfrom = \"nowhere.h5\"\n"
                                        "[[phase]]\nlevel = \"new\"\ngenerations = 1\n"
                                        "points = \"start\"\n");
  Result from = sbb("run -q -c " + load + " --out " + temp_path("load.h5"));
  EXPECT_EQ(from.code, 2);
  const std::string cwd = std::filesystem::current_path().string();
  EXPECT_TRUE(has(from, "phase 1 loads levels from a run file that is not there: tried " +
                            (scratch() / "sub" / "nowhere.h5").string() + " (beside " + load +
                            ") and " + cwd + "/nowhere.h5 (from the working directory)"))
      << from.output;

  // A truncated file: said in bytes, not in HDF5's words.
  const std::string cut = temp_path("errors-cut.h5");
  std::filesystem::copy_file(out, cut);
  const auto size = std::filesystem::file_size(out);
  std::filesystem::resize_file(cut, size / 2);
  for (const char* cmd : {"info ", "evaluate "}) {
    Result r = sbb(cmd + cut);
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_TRUE(has(r, cut + ": the file is truncated (" + std::to_string(size / 2) + " of " +
                           std::to_string(size) + " bytes)")) << cmd << r.output;
    EXPECT_FALSE(has(r, "sblock")) << r.output;
  }
}

// `sbb run -c cfg --out out`, sent SIGINT as soon as a line of its stderr
// contains `marker`: its stderr, wait status and whether the line came.
struct Interrupted {
  std::string err;
  int status = 0;
  bool signalled = false;
};
Interrupted run_interrupted(const std::string& cfg, const std::string& out, const std::string& marker) {
  int fds[2];
  Interrupted r;
  if (pipe(fds) != 0) return r;
  pid_t pid = fork();
  if (pid == 0) {
    std::string bin = std::string(SBB_BINARY_DIR) + "/bin/sbb";
    int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(fds[1], 2);
    close(fds[0]);
    execl(bin.c_str(), bin.c_str(), "run", "-c", cfg.c_str(), "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  char c;
  while (read(fds[0], &c, 1) == 1) {
    r.err += c;
    if (!r.signalled && c == '\n' && r.err.find(marker) != std::string::npos) {
      kill(pid, SIGINT);
      r.signalled = true;
    }
  }
  close(fds[0]);
  waitpid(pid, &r.status, 0);
  return r;
}

// Issue 20, bugs 1 and 9: a signal during the end-of-run work (champion,
// test episodes, analysis records) keeps the checkpoint of the last
// generation, says so, leaves no side files, and `--resume` does only the
// end-of-run work, to the uninterrupted result. That work shows progress
// lines with their own time left, not "left 0s" at the last generation.
TEST(Cli, InterruptDuringTheEndOfRunWorkKeepsEveryGeneration) {
  std::string text = kCorridor;
  text.replace(text.find("validation = 20"), 15, "validation = 40000");
  text.replace(text.find("test = 20"), 9, "test = 40000");
  text.replace(text.find("name = \"cli\""), 12, "name = \"cli\"\nrecord_host_tests = true");
  std::string cfg = write_config("end.toml", text);
  std::string whole = temp_path("end-whole.h5"), cut = temp_path("end-cut.h5");
  Result uninterrupted = sbb("run -c " + cfg + " --out " + whole);
  ASSERT_EQ(uninterrupted.code, 0) << uninterrupted.output;
  for (const char* s : {"end of run 1/4: selecting the champion from ",
                        "end of run 3/4: every host",
                        "end of run 4/4: writing", "end of run done in ",
                        "evolution done, end-of-run work next"})
    EXPECT_TRUE(has(uninterrupted, s)) << s << "\n" << uninterrupted.output;
  EXPECT_FALSE(has(uninterrupted, "left 0s  ")) << uninterrupted.output;

  // The same run, its stderr read until the end-of-run work starts.
  const Interrupted run = run_interrupted(cfg, cut, "end of run 1/");
  const std::string& err = run.err;
  ASSERT_TRUE(run.signalled) << err;
  ASSERT_TRUE(WIFEXITED(run.status)) << err;
  ASSERT_EQ(WEXITSTATUS(run.status), 130) << err;
  EXPECT_NE(err.find("interrupted during the end-of-run work; " + cut +
                     " keeps the checkpoint after generation 3"),
            std::string::npos) << err;
  EXPECT_NE(err.find("sbb run --resume " + cut), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(cut + ".alt"));
  EXPECT_FALSE(std::filesystem::exists(cut + ".lock"));

  Result resumed = sbb("run --resume " + cut);
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_TRUE(has(resumed, "every generation (3) is done; doing the end-of-run work")) << resumed.output;
  EXPECT_FALSE(has(resumed, " gen ")) << "generations were run again:\n" << resumed.output;
  EXPECT_TRUE(has(resumed, "end of run done in ")) << resumed.output;
  EXPECT_EQ(summary(resumed.output), summary(uninterrupted.output));
}

// The two configurations of an --extend test: the corridor with a second
// phase of `generations` (NAME-short.toml) and the same with `more` added
// to it (NAME-long.toml).
std::pair<std::string, std::string> extend_configs(const std::string& name, int generations,
                                                   int more) {
  const std::string phase = "[[phase]]\nlevel = \"new\"\ngenerations = ";
  const std::string rest = "\npoints = \"start_goal\"\n";
  return {write_config(name + "-short.toml", kCorridor + phase + std::to_string(generations) + rest),
          write_config(name + "-long.toml",
                       kCorridor + phase + std::to_string(generations + more) + rest)};
}

// `out` from the first `from` on ("(missing FROM)" if it has none).
std::string tail(const std::string& out, const std::string& from) {
  const size_t p = out.find(from);
  return p == std::string::npos ? "(missing " + from + ")" : out.substr(p);
}

// Issue 20, a researcher's wish: a finished run extended by N generations of
// its last phase ends as a run configured that long from the start: the
// same champion, results and evaluations, and a file that says so.
TEST(Cli, ExtendingAFinishedRunEqualsARunConfiguredThatLong) {
  const auto [short_cfg, long_cfg] = extend_configs("extend", 2, 3);
  std::string whole = temp_path("extend-long.h5"), extended = temp_path("extend-short.h5");
  Result a = sbb("run -q -c " + long_cfg + " --out " + whole);
  ASSERT_EQ(a.code, 0) << a.output;
  ASSERT_EQ(sbb("run -q -c " + short_cfg + " --out " + extended).code, 0);
  Result b = sbb("run --resume " + extended + " --extend 3");
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_TRUE(has(b, "its last phase now has 5 generations (3 more; the champion will be "
                     "selected again)")) << b.output;
  EXPECT_TRUE(has(b, "resuming " + extended + " after generation 5")) << b.output;
  EXPECT_EQ(summary(b.output), summary(a.output));
  // Everything after the file names is the same.
  for (const std::string& args : {std::string(" --points test"), std::string(" --points 25 --seed 4")}) {
    Result ea = sbb("evaluate " + whole + args), eb = sbb("evaluate " + extended + args);
    ASSERT_EQ(eb.code, 0) << eb.output;
    EXPECT_EQ(tail(eb.output, "# host"), tail(ea.output, "# host")) << args;
  }
  EXPECT_TRUE(has(sbb("evaluate " + extended), "matches the stored champion test results: yes"));
  Result replay = sbb("replay " + extended + " --episode 0 --policy");
  EXPECT_EQ(replay.code, 0) << replay.output;
  Result ia = sbb("info " + whole), ib = sbb("info " + extended);
  EXPECT_TRUE(has(ib, "progress: 8 of 8 generations")) << ib.output;
  EXPECT_EQ(tail(ib.output, "phases:"), tail(ia.output, "phases:"));

  Result zero = sbb("run --resume " + extended + " --extend 0");
  EXPECT_EQ(zero.code, 2);
  EXPECT_TRUE(has(zero, "--extend 0: expected an integer in [1, ")) << zero.output;
  Result alone = sbb("run -c " + short_cfg + " --extend 2");
  EXPECT_EQ(alone.code, 2);
  EXPECT_TRUE(has(alone, "--extend N goes with --resume")) << alone.output;
  Result generations = sbb("run --resume " + extended + " --generations 9");
  EXPECT_EQ(generations.code, 2);
  EXPECT_TRUE(has(generations, "use --extend N")) << generations.output;
}

// --extend on a run that was interrupted (not finished): the generations
// are added to its last phase and the run resumes from its checkpoint to
// the result of a run configured that long from the start.
TEST(Cli, ExtendingAnInterruptedRunEqualsARunConfiguredThatLong) {
  const auto [short_cfg, long_cfg] = extend_configs("extend-cut", 100, 3);
  std::string whole = temp_path("extend-cut-long.h5"), cut = temp_path("extend-cut-short.h5");
  Result a = sbb("run -q -c " + long_cfg + " --out " + whole);
  ASSERT_EQ(a.code, 0) << a.output;
  // Interrupted in its first generation: ~100 corridor generations (about
  // a second) are left when the signal comes.
  const Interrupted cut_run = run_interrupted(short_cfg, cut, " gen 1/3");
  ASSERT_TRUE(cut_run.signalled) << cut_run.err;
  ASSERT_TRUE(WIFEXITED(cut_run.status) && WEXITSTATUS(cut_run.status) == 130) << cut_run.err;
  Result before = sbb("info " + cut);
  ASSERT_FALSE(has(before, "progress: 103 of 103")) << before.output;
  Result b = sbb("run --resume " + cut + " --extend 3");
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_TRUE(has(b, "its last phase now has 103 generations (3 more)\n")) << b.output;
  EXPECT_FALSE(has(b, "the champion will be selected again")) << b.output;
  EXPECT_TRUE(has(b, "resuming " + cut + " after generation ")) << b.output;
  EXPECT_EQ(summary(b.output), summary(a.output));
  Result ia = sbb("info " + whole), ib = sbb("info " + cut);
  EXPECT_TRUE(has(ib, "progress: 106 of 106 generations")) << ib.output;
  EXPECT_EQ(tail(ib.output, "phases:"), tail(ia.output, "phases:"));
}

TEST(Cli, LoadPhaseReusesTheLevelsOfAnotherRun) {
  // Run A: two levels. Run B: A's level 0 loaded, then a new level on top
  // (thesis 5.2.5's alternate goal is this with another exit).
  std::string two = std::string(kCorridor) +
                    "[[phase]]\nlevel = \"new\"\ngenerations = 2\npoints = \"start\"\n";
  std::string a = temp_path("a.h5");
  ASSERT_EQ(sbb("run -q -c " + write_config("a.toml", two) + " --out " + a).code, 0);
  std::string b_text = kCorridor;
  b_text.replace(b_text.find("[[phase]]"), std::string::npos,
                 "[[phase]]\nlevel = \"load\"\nfrom = \"" + a +
                     "\"\nlevels = 1\n[[phase]]\nlevel = \"new\"\ngenerations = 3\n"
                     "points = \"start\"\n");
  std::string b = temp_path("b.h5");
  Result r = sbb("run -c " + write_config("b.toml", b_text) + " --out " + b);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(has(r, "phase 1/2: load levels from " + a)) << r.output;
  EXPECT_TRUE(has(r, "(level 1)")) << r.output;
  // Loading from a missing or incomplete file is a clear error.
  std::string c_text = b_text;
  c_text.replace(c_text.find(a), a.size(), "/nonexistent/run.h5");
  const std::string c_out = temp_path("c.h5");
  Result c = sbb("run -q -c " + write_config("c.toml", c_text) + " --out " + c_out);
  EXPECT_EQ(c.code, 2);
  EXPECT_TRUE(has(c, "/nonexistent/run.h5")) << c.output;
  EXPECT_FALSE(std::filesystem::exists(c_out)) << "no run file is left behind";
}

// Found by the crash soak (docs/reliability.md, "Full disk"): past
// RLIMIT_FSIZE `sbb run` died of SIGXFSZ without a word; with the signal
// ignored, HDF5's exit handler then crashed (SIGSEGV) on the file whose
// close had failed. Now: exit 2 with the run file named, and it resumes.
TEST(Cli, AFullDiskEndsWithAClearErrorAndTheRunResumes) {
  std::string cfg = write_config("full.toml", kCorridor);
  std::string whole = temp_path("full-whole.h5");
  Result w = sbb("run -q -c " + cfg + " --out " + whole);
  ASSERT_EQ(w.code, 0) << w.output;
  // A limit below the finished file's size (ulimit -f counts KiB).
  const auto limit_kib = std::filesystem::file_size(whole) * 85 / 100 / 1024;
  std::string out = temp_path("full.h5");
  Result r = sbb("run -q -c " + cfg + " --out " + out);  // reference summary
  std::filesystem::remove(out);
  const Result full = shell("ulimit -f " + std::to_string(limit_kib) + "; " + SBB_BINARY_DIR +
                            "/bin/sbb run -q -c " + cfg + " --out " + out);
  const std::string& output = full.output;
  ASSERT_NE(full.code, -1) << "killed by signal: " << output;
  EXPECT_EQ(full.code, 2) << output;
  EXPECT_NE(output.find("sbb: error: " + out + ":"), std::string::npos) << output;
  Result resumed = sbb("run -q --resume " + out);
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  auto summary = [](const std::string& text) { return text.substr(0, text.find(" took ")); };
  EXPECT_EQ(summary(resumed.output), summary(r.output));
}

}  // namespace

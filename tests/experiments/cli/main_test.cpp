// tests/experiments/cli/main_test.cpp: the `sbb` program as a user meets it:
// help texts, the effective configuration, overrides, and clear errors.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

Result sbb(const std::string& args) {
  std::string cmd = std::string(SBB_BINARY_DIR) + "/bin/sbb " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool has(const Result& r, const std::string& part) { return r.output.find(part) != std::string::npos; }

// A configuration file in the test's temporary folder.
std::string write_config(const std::string& name, const std::string& text) {
  auto dir = std::filesystem::temp_directory_path() / "sbb_cli_test";
  std::filesystem::create_directories(dir);
  auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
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
  EXPECT_TRUE(has(r, "p_md = 0.7"));  // a default, filled in
  EXPECT_TRUE(has(r, "width = 9"));   // the domain's default
}

TEST(Cli, RunPrintsTheChampionsTestCount) {
  std::string cfg = write_config("run.toml", kCorridor);
  Result r = sbb("run -c " + cfg + " --quiet");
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
  EXPECT_TRUE(has(o, "--set sbb.omega: expected an integer in [2, 10000], got 1")) << o.output;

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

}  // namespace

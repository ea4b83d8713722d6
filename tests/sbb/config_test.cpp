// tests/sbb/config_test.cpp: typed reading, defaults, positions in errors,
// unknown keys and command-line overrides.
#include "sbb/config.h"

#include <gtest/gtest.h>

namespace sbb {
namespace {

// The message of the ConfigError `f` throws.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, ReadsValuesAndWritesDefaults) {
  Config c = Config::from_string("[sbb]\nomega = 12\np_md = 0.5\n", "t.toml");
  ConfigTable t = c.root().table("sbb");
  EXPECT_EQ(t.integer("omega", 10, 2, 100), 12);
  EXPECT_DOUBLE_EQ(t.number("p_md", 0.7, 0, 1), 0.5);
  EXPECT_EQ(t.integer("hsize", 120, 2, 1000), 120);  // default
  EXPECT_NE(c.to_toml().find("hsize = 120"), std::string::npos);
  EXPECT_NO_THROW(t.finish());
}

TEST(Config, UnknownKeyNamesTheKeyAndLine) {
  Config c = Config::from_string("[sbb]\nomega = 12\nomgea = 3\n", "t.toml");
  ConfigTable t = c.root().table("sbb");
  t.integer("omega", 10, 2, 100);
  std::string e = error_of([&] { t.finish(); });
  EXPECT_NE(e.find("t.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("sbb.omgea"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
}

TEST(Config, OutOfRangeAndWrongTypeAreErrors) {
  Config c = Config::from_string("[sbb]\nomega = 1\np_md = \"x\"\n", "t.toml");
  ConfigTable t = c.root().table("sbb");
  std::string e1 = error_of([&] { t.integer("omega", 10, 2, 100); });
  EXPECT_NE(e1.find("t.toml:2"), std::string::npos) << e1;
  EXPECT_NE(e1.find("[2, 100]"), std::string::npos) << e1;
  std::string e2 = error_of([&] { t.number("p_md", 0.7, 0, 1); });
  EXPECT_NE(e2.find("t.toml:3"), std::string::npos) << e2;
  EXPECT_NE(e2.find("expected a number"), std::string::npos) << e2;
}

TEST(Config, ChoiceListsTheAlternatives) {
  Config c = Config::from_string("[domain]\nplant = \"box3d\"\n", "t.toml");
  ConfigTable t = c.root().table("domain");
  std::string e = error_of([&] { t.choice("plant", "box2d", {"box2d", "reference"}); });
  EXPECT_NE(e.find("\"box2d\", \"reference\""), std::string::npos) << e;
  EXPECT_NE(e.find("box3d"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorGivesThePosition) {
  std::string e = error_of([] { Config::from_string("[sbb]\nomega = = 3\n", "bad.toml"); });
  EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
}

TEST(Config, SetOverridesKeysAndArrayElements) {
  Config c = Config::from_string(
      "[sbb]\nomega = 12\n[[phase]]\ngenerations = 5\n[[phase]]\ngenerations = 6\n", "t.toml");
  c.set("sbb.omega=20");
  c.set("phase.1.generations=9");
  c.set("domain.plant=reference");  // bare word: a string; creates the table
  ConfigTable r = c.root();
  EXPECT_EQ(r.table("sbb").integer("omega", 10, 2, 100), 20);
  EXPECT_EQ(r.tables("phase")[1].integer("generations", 1, 1, 100), 9);
  EXPECT_EQ(r.table("domain").string("plant", ""), "reference");
}

TEST(Config, ErrorsInOverridesNameTheOverride) {
  Config c = Config::from_string("[sbb]\nomega = 12\n", "t.toml");
  c.set("sbb.omega=1");
  ConfigTable t = c.root().table("sbb");
  std::string e = error_of([&] { t.integer("omega", 10, 2, 100); });
  EXPECT_NE(e.find("--set sbb.omega"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { c.set("phase.3.generations=1"); }).find("--set phase.3"),
            std::string::npos);
  EXPECT_NE(error_of([&] { c.set("novalue"); }).find("KEY=VALUE"), std::string::npos);
}

TEST(Config, NumbersChecksLengthAndElements) {
  Config c = Config::from_string("exit = [0.5, 0.9]\nbad = [1, \"a\"]\n", "t.toml");
  ConfigTable r = c.root();
  EXPECT_EQ(r.numbers("exit", {}, 2), (std::vector<double>{0.5, 0.9}));
  EXPECT_NE(error_of([&] { r.numbers("exit", {}, 3); }).find("expected 3 numbers"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.numbers("bad", {}); }).find("t.toml:2"), std::string::npos);
}

}  // namespace
}  // namespace sbb

// tests/base/config_test.cpp: typed reading, defaults, positions in errors,
// unknown keys and command-line overrides.
#include "base/config.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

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

// Issue 14: "expected an integer, got a number" for 2.5; ranges printed as
// [9.9999999999999995e-07, 180].
TEST(Config, MessagesQuoteTheValueAndShortNumbers) {
  Config c = Config::from_string("a = 2.5\nb = \"x\"\nc = 1e-7\n", "t.toml");
  ConfigTable r = c.root();
  EXPECT_NE(error_of([&] { r.integer("a", 1, 0, 9); }).find("expected an integer, got 2.5"),
            std::string::npos);
  EXPECT_NE(error_of([&] { r.integer("b", 1, 0, 9); }).find("got \"x\""), std::string::npos);
  std::string e = error_of([&] { r.number("c", 1, 1e-6, 180); });
  EXPECT_NE(e.find("expected a number in [1e-06, 180], got 1e-07"), std::string::npos) << e;
  std::string o = error_of([&] { r.required_number("a", 2.5, 3, true); });
  EXPECT_NE(o.find("expected a number in (2.5, 3], got 2.5"), std::string::npos) << o;
}

// Issue 14: `--set foo.bar=1` blamed the file ("quick.toml: foo: unknown key").
TEST(Config, UnknownKeysFromSetNameTheArgumentAndTheChoices) {
  Config c = Config::from_string("[sbb]\nomega = 12\n", "t.toml");
  c.set("foo.bar=1");
  c.set("sbb.omgea=3");
  ConfigTable r = c.root();
  ConfigTable sbb = r.table("sbb");
  sbb.integer("omega", 10, 2, 100);
  EXPECT_EQ(error_of([&] { sbb.finish(); }),
            "--set sbb.omgea=3: unknown key (expected one of: omega)");
  EXPECT_EQ(error_of([&] { r.finish(); }),
            "--set foo.bar=1: foo: unknown key (expected one of: sbb)");
}

// Issue 14: `--seed -3` ran seed 1. A shorthand goes through the key's rule
// and its errors name the option as typed.
TEST(Config, ShorthandsAreCheckedByTheKeysRule) {
  Config c = Config::from_string("[run]\nseed = 4\n", "t.toml");
  c.set("run.seed", "-3", "--seed -3");
  EXPECT_EQ(error_of([&] { c.root().table("run").integer("seed", 1, 0, INT64_MAX); }),
            "--seed -3: expected an integer in [0, 9223372036854775807], got -3");
  // Too large for TOML: an error, not a string or a clamped number.
  std::string e = error_of([&] { c.set("run.seed", "18446744073709551615", "--seed X"); });
  EXPECT_EQ(e.rfind("--seed X: cannot read 18446744073709551615 as a number", 0), 0u) << e;
  EXPECT_EQ(parse_integer_option("--generations 5", "5", 1, 10), 5);
  EXPECT_EQ(error_of([] { parse_integer_option("--generations 0", "0", 1, 10); }),
            "--generations 0: expected an integer in [1, 10], got 0");
  EXPECT_EQ(error_of([] { parse_integer_option("--generations 2.5", "2.5", 1, 10); }),
            "--generations 2.5: expected an integer, got 2.5");
}

// The reader of the TOML world files: required keys, rows, positions
// without columns.
TEST(Config, RequiredKeysRowsAndLinePositions) {
  Config c = Config::from_string("[w]\np = [[0, 1], [2, 3, 4]]\nq = [[0, 1], [2, 3]]\n", "t.truck",
                                 Positions::line);
  ConfigTable w = c.root().table("w");
  EXPECT_EQ(error_of([&] { w.required_number("x", 0, 1); }),
            "t.truck:1: missing key w.x (expected a number in [0, 1])");
  EXPECT_EQ(error_of([&] { w.required_number_rows("p", 2, 4, 2); }),
            "t.truck:2: w.p[1]: expected 2 numbers, got 3");
  EXPECT_EQ(w.required_number_rows("q", 2, 4, 2), (std::vector<std::vector<double>>{{0, 1}, {2, 3}}));
  EXPECT_EQ(w.line("q"), 3);
  Config extra = Config::from_string("[w]\nq = 1\nz = 2\n", "t.truck", Positions::line);
  ConfigTable x = extra.root().table("w");
  x.required_integer("q", 0, 9);
  EXPECT_EQ(error_of([&] { x.finish(); }), "t.truck:3: w.z: unknown key (expected one of: q)");
}

// Issue 14: a copied configuration's "cannot open the maze file" did not
// say which path it tried.
TEST(Config, ExistingFileNamesEveryPlaceTried) {
  Config c = Config::from_string("[domain]\nworld = \"no/such.maze\"\n", "t.toml");
  ConfigTable d = c.root().table("domain");
  std::string e = error_of([&] { d.existing_file("world", "the maze file", "x.maze"); });
  EXPECT_NE(e.find("t.toml:2:9: domain.world: cannot find the maze file \"no/such.maze\": tried "),
            std::string::npos) << e;
  EXPECT_NE(e.find("/no/such.maze (from the working directory)"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorsSayNotValidToml) {
  std::string e = error_of([] { Config::from_string("a = = 1\n", "t.truck", Positions::line); });
  EXPECT_EQ(e.rfind("t.truck:1: not valid TOML: ", 0), 0u) << e;
}

// Issue 14: the effective configuration showed toml++'s 17 digits
// (p_md = 0.69999999999999996). It must show the shortest text and read
// back to the same bits (resume rebuilds the run from this text).
TEST(Config, EffectiveTomlHasShortestFloatsThatReadBackExactly) {
  const std::vector<double> awkward = {0.7, 0.1, 1e-06, 2e21, 1.0, -0.0, 5e-324,
                                       1.7976931348623157e308, 0.30000000000000004, 123456.789};
  const char* const keys[] = {"v0", "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9"};
  Config c = Config::from_string("[sbb]\nname = \"@sbb-float-0@ x\"\n", "t.toml");
  ConfigTable t = c.root().table("sbb");
  EXPECT_EQ(t.number("p_md", 0.7, 0, 1), 0.7);  // a default written into the document
  for (size_t i = 0; i < awkward.size(); ++i)
    t.number(keys[i], awkward[i], -1e308 * 10, 1e308 * 10);
  t.numbers("list", awkward, -1);
  c.set("sbb.rate=0.2");
  EXPECT_EQ(t.number("rate", 0.0, 0, 1), 0.2);
  const std::string text = c.to_toml();
  EXPECT_NE(text.find("p_md = 0.7\n"), std::string::npos) << text;
  EXPECT_NE(text.find("v1 = 0.1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("v2 = 1e-06\n"), std::string::npos) << text;
  EXPECT_NE(text.find("v4 = 1.0\n"), std::string::npos) << text;  // still a float
  EXPECT_NE(text.find("name = '@sbb-float-0@ x'"), std::string::npos) << text;  // strings untouched
  EXPECT_EQ(text.find("99999"), std::string::npos) << text;

  Config back = Config::from_string(text, "effective.toml");
  ConfigTable b = back.root().table("sbb");
  auto bits = [](double v) { return std::bit_cast<uint64_t>(v); };
  EXPECT_EQ(bits(b.number("p_md", 0.0, 0, 1)), bits(0.7));
  for (size_t i = 0; i < awkward.size(); ++i)
    EXPECT_EQ(bits(b.number(keys[i], 0.0, -1e308 * 10, 1e308 * 10)), bits(awkward[i]))
        << i << "\n" << text;
  std::vector<double> list = b.numbers("list", {}, -1);
  ASSERT_EQ(list.size(), awkward.size()) << text;
  for (size_t i = 0; i < awkward.size(); ++i) EXPECT_EQ(bits(list[i]), bits(awkward[i])) << i;
  EXPECT_EQ(b.string("name", ""), "@sbb-float-0@ x");
  EXPECT_EQ(back.to_toml(), text);  // a fixed point
  // A short array stays on one line, as toml++ writes it for the numbers.
  Config arr = Config::from_string("steering_deg = [0.0, 30.0, -30.0]\nat = 'a@b'\n", "a.toml");
  EXPECT_NE(arr.to_toml().find("steering_deg = [ 0.0, 30.0, -30.0 ]"), std::string::npos) << arr.to_toml();
  EXPECT_NE(arr.to_toml().find("at = 'a@b'"), std::string::npos) << arr.to_toml();
}

}  // namespace
}  // namespace sbb

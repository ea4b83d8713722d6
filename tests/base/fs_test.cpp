// tests/base/fs_test.cpp: base/fs.h: lock files, atomic writes, durable
// renames, temporary folders and TOML quoting (read back with toml++).
#include "base/fs.h"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tests/support/scratch.h"

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// flock(2) locks belong to an open file description, so a second FileLock
// on the same file in this process is refused as another process's would be.
TEST(FileLock, SecondLockIsRefusedUntilTheFirstGoes) {
  sbb::testing::ScratchDir dir("fs-test");
  const std::string path = dir.file("x.lock");
  {
    base::FileLock a(path);
    EXPECT_TRUE(a.held());
    EXPECT_TRUE(fs::exists(path));
    base::FileLock b(path);
    EXPECT_FALSE(b.held());
    EXPECT_TRUE(base::locked_elsewhere(path));
  }
  EXPECT_TRUE(fs::exists(path));  // not asked to remove it
  EXPECT_FALSE(base::locked_elsewhere(path));
  base::FileLock c(path);
  EXPECT_TRUE(c.held());
}

TEST(FileLock, RemovesItsFileOnlyWhenHeld) {
  sbb::testing::ScratchDir dir("fs-test");
  const std::string path = dir.file("run.h5.lock");
  {
    base::FileLock a(path, /*remove_when_released=*/true);
    ASSERT_TRUE(a.held());
    {
      base::FileLock b(path, /*remove_when_released=*/true);
      EXPECT_FALSE(b.held());
    }
    EXPECT_TRUE(fs::exists(path)) << "a refused lock removed the holder's file";
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(FileLock, NamesTheFileItCannotCreate) {
  sbb::testing::ScratchDir dir("fs-test");
  const std::string path = dir.file("no/such/folder/x.lock");
  try {
    base::FileLock a(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": cannot create"), std::string::npos) << e.what();
  }
}

TEST(LockedElsewhere, FalseForAMissingOrFreeFile) {
  sbb::testing::ScratchDir dir("fs-test");
  EXPECT_FALSE(base::locked_elsewhere(dir.file("missing")));
  std::ofstream(dir.file("free")) << "x";
  EXPECT_FALSE(base::locked_elsewhere(dir.file("free")));
}

TEST(WriteFileAtomically, WritesAndReplacesLeavingNoTemporary) {
  sbb::testing::ScratchDir dir("fs-test");
  const std::string path = dir.file("batch.toml");
  base::write_file_atomically(path, "first\n");
  EXPECT_EQ(read(path), "first\n");
  const std::string big(1 << 20, 'z');
  base::write_file_atomically(path, big);
  EXPECT_EQ(read(path), big);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1u);
}

TEST(WriteFileAtomically, FailsNamingTheFileAndKeepsTheOld) {
  sbb::testing::ScratchDir dir("fs-test");
  const std::string missing = dir.file("no/such/batch.toml");
  EXPECT_THROW(base::write_file_atomically(missing, "x"), std::runtime_error);
  try {
    base::write_file_atomically(missing, "x");
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing + ".tmp"), std::string::npos) << e.what();
  }
  // A folder in the way of the rename: the old content stays.
  const std::string path = dir.file("kept");
  fs::create_directory(path);
  std::ofstream(dir.file("kept") + "/inside") << "x";
  EXPECT_THROW(base::write_file_atomically(path, "new"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(path));
}

TEST(RenameDurably, MovesTheFileOrNamesTheTarget) {
  sbb::testing::ScratchDir dir("fs-test");
  const std::string from = dir.file("run.h5.partial"), to = dir.file("run.h5");
  std::ofstream(from) << "complete";
  base::rename_durably(from, to);
  EXPECT_FALSE(fs::exists(from));
  EXPECT_EQ(read(to), "complete");
  try {
    base::rename_durably(from, to);  // gone now
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(to + ": "), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(to), "complete");
}

TEST(Sync, SkipsWhatCannotBeOpened) {
  sbb::testing::ScratchDir dir("fs-test");
  EXPECT_NO_THROW(base::sync_file(dir.file("missing")));
  EXPECT_NO_THROW(base::sync_folder(dir.path() / "missing"));
  EXPECT_NO_THROW(base::sync_folder(""));
}

TEST(MakeTempFolder, FreshEmptyFoldersWithThePrefix) {
  sbb::testing::ScratchDir dir("fs-test");
  const fs::path a = base::make_temp_folder("sbb-x-", dir.path());
  const fs::path b = base::make_temp_folder("sbb-x-", dir.path());
  EXPECT_NE(a, b);
  for (const fs::path& p : {a, b}) {
    EXPECT_TRUE(fs::is_directory(p));
    EXPECT_TRUE(fs::is_empty(p));
    EXPECT_EQ(p.parent_path(), dir.path());
    EXPECT_EQ(p.filename().string().rfind("sbb-x-", 0), 0u) << p;
  }
  const fs::path t = base::make_temp_folder("sbb-fs-test-");
  EXPECT_EQ(t.parent_path(), fs::temp_directory_path());
  fs::remove(t);
  EXPECT_THROW(base::make_temp_folder("x-", dir.path() / "missing"), std::runtime_error);
}

// Every string comes back from a TOML parser as it went in.
TEST(TomlString, ReadsBackAsWritten) {
  for (const std::string& s :
       {std::string(""), std::string("plain"), std::string("a \"quoted\" word"),
        std::string("C:\\path\\to\\file"), std::string("line\nbreak\ttab"),
        std::string("bell\x07 and del\x7f and nul") + '\0' + "end",
        std::string("\xc3\xa9t\xc3\xa9 /tmp/d\xc3\xa9j\xc3\xa0")}) {
    const std::string doc = "k = " + base::toml_string(s) + "\n";
    toml::table t;
    try {
      t = toml::parse(doc);
    } catch (const toml::parse_error& e) {
      FAIL() << doc << ": " << e.description();
    }
    EXPECT_EQ(t["k"].value<std::string>().value_or("?"), s) << doc;
  }
  EXPECT_EQ(base::toml_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(base::toml_string("\x01"), "\"\\u0001\"");
}

}  // namespace

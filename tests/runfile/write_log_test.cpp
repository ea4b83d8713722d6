// tests/runfile/write_log_test.cpp: the recording file driver:
// HDF5 works through it as through the default driver, and replaying what it
// recorded onto a copy of the file before the change makes the copy
// byte-identical to the changed file, over a chain of transactions that
// create, append to, shrink and delete datasets.
#include "runfile/write_log.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>

#include "tests/support/run_support.h"

namespace runfile {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

void transaction(hid_t f, int k) {
  const h5::Storage st{256, 4};
  if (k == 0) {
    h5::create(f, "a", std::vector<double>{}, 3, st);
    h5::create(f, "b", std::vector<int64_t>{1, 2, 3}, 0, h5::Storage{});
  }
  std::vector<double> rows;
  for (int i = 0; i < 300 * (k + 1); ++i) rows.push_back(i * 0.5 + k);
  h5::append(f, "a", rows, 3);
  h5::set_attr(f, "k", static_cast<int64_t>(k));
  if (k == 2) h5::resize(f, "a", 10);
  if (k == 3) {
    h5::unlink(f, "b");
    h5::Handle g = h5::create_group(f, "group");
    h5::write_string(g.id(), "text", std::string(5000, 'x'));
  }
}

TEST(WriteLog, ReplayMakesACopyByteIdentical) {
  TempDir dir;
  const std::string a = dir.file("a.h5"), b = dir.file("b.h5");
  h5::create_file(a).close("close");
  fs::copy_file(a, b);
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE("transaction " + std::to_string(k));
    WriteLog log;
    h5::Handle f = open_recorded(a, &log);
    transaction(f.id(), k);
    f.close("close");
    EXPECT_GT(log.bytes(), 0u);
    EXPECT_NE(testing::read_bytes(a), testing::read_bytes(b));
    log.replay(b);
    ASSERT_EQ(testing::read_bytes(a), testing::read_bytes(b));
  }
  // The result is an ordinary HDF5 file.
  h5::Handle f = h5::open_file(b, false);
  EXPECT_EQ(h5::attr_int(f.id(), "k"), 4);
  EXPECT_EQ(h5::dims(f.id(), "a").rows, 10u + 400u + 500u);  // cut to 10, then 1200 and 1500 values
  EXPECT_FALSE(h5::exists(f.id(), "b"));
}

TEST(WriteLog, AReplayOntoAnotherFileIsNotTheSame) {
  // The log is of byte changes: it only reproduces the file it was recorded
  // on if applied to an identical copy (which is why RunFile discards its
  // copy whenever a transaction fails).
  TempDir dir;
  const std::string a = dir.file("a.h5"), b = dir.file("b.h5");
  h5::create_file(a).close("close");
  h5::create_file(b).close("close");
  {
    h5::Handle f = h5::open_file(b, true);
    h5::set_attr(f.id(), "other", std::string(300, 'y'));
  }
  WriteLog log;
  h5::Handle f = open_recorded(a, &log);
  transaction(f.id(), 0);
  f.close("close");
  log.replay(b);
  EXPECT_NE(testing::read_bytes(a), testing::read_bytes(b));
}

}  // namespace
}  // namespace runfile

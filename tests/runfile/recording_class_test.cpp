// tests/runfile/recording_class_test.cpp: the recording
// driver's class builds for every HDF5 layout of H5FD_class_t. CI has HDF5
// 1.10 only, so the 1.12 and 1.14 layouts are restated here from those
// versions' headers (H5FDpublic.h in 1.12, H5FDdevelop.h in 1.14: the
// fields by name and type; the order does not matter, since
// recording_class() assigns by name). If recording_class() named a field a
// layout lacks, or gave one the wrong type, this file would not compile;
// the tests check that each version's own fields are set.
#include "runfile/recording_class.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace runfile {
namespace {

// The fields every version shares (1.10's struct, minus fl_map).
#define SBB_H5FD_CLASS_COMMON_FIELDS                                                        \
  const char* name;                                                                         \
  haddr_t maxaddr;                                                                          \
  H5F_close_degree_t fc_degree;                                                             \
  herr_t (*terminate)(void);                                                                \
  hsize_t (*sb_size)(H5FD_t*);                                                              \
  herr_t (*sb_encode)(H5FD_t*, char*, unsigned char*);                                      \
  herr_t (*sb_decode)(H5FD_t*, const char*, const unsigned char*);                          \
  size_t fapl_size;                                                                         \
  void* (*fapl_get)(H5FD_t*);                                                               \
  void* (*fapl_copy)(const void*);                                                          \
  herr_t (*fapl_free)(void*);                                                               \
  size_t dxpl_size;                                                                         \
  void* (*dxpl_copy)(const void*);                                                          \
  herr_t (*dxpl_free)(void*);                                                               \
  H5FD_t* (*open)(const char*, unsigned, hid_t, haddr_t);                                   \
  herr_t (*close)(H5FD_t*);                                                                 \
  int (*cmp)(const H5FD_t*, const H5FD_t*);                                                 \
  herr_t (*query)(const H5FD_t*, unsigned long*);                                           \
  herr_t (*get_type_map)(const H5FD_t*, H5FD_mem_t*);                                       \
  haddr_t (*alloc)(H5FD_t*, H5FD_mem_t, hid_t, hsize_t);                                    \
  herr_t (*free)(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, hsize_t);                             \
  haddr_t (*get_eoa)(const H5FD_t*, H5FD_mem_t);                                            \
  herr_t (*set_eoa)(H5FD_t*, H5FD_mem_t, haddr_t);                                          \
  haddr_t (*get_eof)(const H5FD_t*, H5FD_mem_t);                                            \
  herr_t (*get_handle)(H5FD_t*, hid_t, void**);                                             \
  herr_t (*read)(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, size_t, void*);                       \
  herr_t (*write)(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, size_t, const void*);                \
  herr_t (*flush)(H5FD_t*, hid_t, hbool_t);                                                 \
  herr_t (*truncate)(H5FD_t*, hid_t, hbool_t);                                              \
  herr_t (*lock)(H5FD_t*, hbool_t);                                                         \
  herr_t (*unlock)(H5FD_t*);

using ClassValue = int;  // H5FD_class_value_t (1.12+)

// HDF5 1.12: a driver number first, `del` after unlock.
struct Class_1_12 {
  ClassValue value;
  SBB_H5FD_CLASS_COMMON_FIELDS
  herr_t (*del)(const char*, hid_t);
  H5FD_mem_t fl_map[H5FD_MEM_NTYPES];
};

// HDF5 1.14: a struct version, the number, vector and selection I/O, del, ctl.
struct Class_1_14 {
  unsigned version;
  ClassValue value;
  SBB_H5FD_CLASS_COMMON_FIELDS
  herr_t (*read_vector)(H5FD_t*, hid_t, uint32_t, H5FD_mem_t[], haddr_t[], size_t[], void*[]);
  herr_t (*write_vector)(H5FD_t*, hid_t, uint32_t, H5FD_mem_t[], haddr_t[], size_t[], const void*[]);
  herr_t (*read_selection)(H5FD_t*, H5FD_mem_t, hid_t, size_t, hid_t[], hid_t[], haddr_t[], size_t[],
                           void*[]);
  herr_t (*write_selection)(H5FD_t*, H5FD_mem_t, hid_t, size_t, hid_t[], hid_t[], haddr_t[],
                            size_t[], const void*[]);
  herr_t (*del)(const char*, hid_t);
  herr_t (*ctl)(H5FD_t*, uint64_t, uint64_t, const void*, void**);
  H5FD_mem_t fl_map[H5FD_MEM_NTYPES];
};
#undef SBB_H5FD_CLASS_COMMON_FIELDS

template <class Class>
void expect_common(const Class& c) {
  const RecordingCallbacks& cb = recording_callbacks();
  EXPECT_STREQ(c.name, "sbb_recording");
  EXPECT_EQ(c.write, cb.write);
  EXPECT_EQ(c.truncate, cb.truncate);
  EXPECT_EQ(c.open, cb.open);
  EXPECT_EQ(c.fapl_size, cb.fapl_size);
  EXPECT_EQ(c.alloc, nullptr);  // HDF5's default allocator
  EXPECT_EQ(c.fl_map[H5FD_MEM_DRAW], H5FD_MEM_DRAW);
  EXPECT_EQ(c.fl_map[H5FD_MEM_OHDR], H5FD_MEM_SUPER);
}

TEST(RecordingClass, FillsTheInstalledLayout) {
  const H5FD_class_t c = recording_class<H5FD_class_t>(recording_callbacks());
  expect_common(c);
#if H5_VERSION_GE(1, 13, 0)
  EXPECT_EQ(c.version, H5FD_CLASS_VERSION);
#endif
}

TEST(RecordingClass, FillsTheLayoutOf1_12) {
  const Class_1_12 c = recording_class<Class_1_12>(recording_callbacks());
  expect_common(c);
  EXPECT_EQ(c.value, kRecordingDriverValue);
  EXPECT_GE(c.value, 256);  // the range for unregistered drivers
  EXPECT_LE(c.value, 511);
  EXPECT_EQ(c.del, nullptr);
}

TEST(RecordingClass, FillsTheLayoutOf1_14) {
  const Class_1_14 c = recording_class<Class_1_14>(recording_callbacks());
  expect_common(c);
  EXPECT_EQ(c.version, 1u);  // 1.14's H5FD_CLASS_VERSION
  EXPECT_EQ(c.value, kRecordingDriverValue);
  // No vector or selection I/O: HDF5 turns them into calls of `write`,
  // which records them.
  EXPECT_EQ(c.write_vector, nullptr);
  EXPECT_EQ(c.write_selection, nullptr);
  EXPECT_EQ(c.ctl, nullptr);
}

}  // namespace
}  // namespace runfile

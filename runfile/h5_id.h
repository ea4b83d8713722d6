// runfile/h5_id.h: HDF5's identifier, size and status types as the run-file
// library's headers name them, so that no header others include needs
// <hdf5.h> (only runfile/'s sources and tests/ include it: docs/design.md,
// "External headers"). runfile/h5.cpp checks that they are HDF5's.
#pragma once

#include <cstdint>

namespace runfile::h5 {

using Id = int64_t;               // hid_t (HDF5 1.10 and later)
using Size = unsigned long long;  // hsize_t: element counts, rows, dimensions
using Status = int;               // herr_t: < 0 on failure
inline constexpr Id kInvalidId = -1;  // H5I_INVALID_HID

}  // namespace runfile::h5

// runfile/h5_id.h: an HDF5 identifier (hid_t) as the run-file library's
// headers name it, so that a header whose functions take one need not
// include <hdf5.h>. runfile/h5.cpp checks that it is hid_t.
#pragma once

#include <cstdint>

namespace runfile::h5 {

using Id = int64_t;  // hid_t (HDF5 1.10 and later)

}  // namespace runfile::h5

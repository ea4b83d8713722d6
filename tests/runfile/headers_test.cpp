// tests/runfile/headers_test.cpp: the run-file library's headers, the ones
// the rest of the project includes, do not bring in <hdf5.h> (they name
// HDF5's types by runfile/h5_id.h's aliases; runfile/h5.cpp checks those
// against HDF5's). Only recording_class.h, the recording driver's own table
// of HDF5 callbacks (write_log.cpp's), needs it, and is left out here.
// This file must include nothing else that could include <hdf5.h>.
#include <gtest/gtest.h>

#include "runfile/baseline_file.h"
#include "runfile/end_of_run.h"
#include "runfile/episode_log.h"
#include "runfile/h5.h"
#include "runfile/h5_id.h"
#include "runfile/layout.h"
#include "runfile/minari.h"
#include "runfile/recorder.h"
#include "runfile/records.h"
#include "runfile/run_file.h"
#include "runfile/state_io.h"
#include "runfile/table.h"
#include "runfile/write_log.h"

// H5public.h defines H5_VERS_MAJOR: had any header above included
// <hdf5.h>, it would be defined here.
#ifdef H5_VERS_MAJOR
constexpr bool kHdf5Included = true;
#else
constexpr bool kHdf5Included = false;
#endif

TEST(RunfileHeaders, NoneBringsInHdf5) {
  EXPECT_FALSE(kHdf5Included) << "a runfile/ header others include includes <hdf5.h>";
}

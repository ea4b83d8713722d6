// fuzz/runfile_fuzz.cpp: the run-file reader (runfile/): opening
// a run file and every read that `sbb evaluate`, `sbb replay`, `sbb run
// --resume` and `sbb export --minari` make of it. Input: the bytes of a run
// file (seeds: small real run files, fuzz/corpus/runfile_fuzz/; HDF5's
// metadata checksums reject most damage to the file's structure, so what
// gets through is mostly damaged content: datasets, attributes, the logged
// configuration and world).
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>

#include "experiments/cli/commands.h"
#include "experiments/cli/run_setup.h"
#include "fuzz/fuzz_support.h"
#include "runfile/run_file.h"

namespace fs = std::filesystem;

namespace {

// The reads of evaluate, replay and export, on an open file. Each may throw
// std::runtime_error with a message: that is a clear error, not a finding.
void read_everything(const std::string& path, const fs::path& dir) {
  runfile::RunFile file = runfile::RunFile::open(path);
  (void)file.config_text();
  (void)file.world_text();
  (void)file.world_name();
  (void)file.generations();
  runfile::EpisodeReader log = file.log();
  for (int64_t n = 0; n < log.episodes() && n < 32; ++n) (void)log.read(n);
  if (file.info().episodes > 0) (void)file.episode(file.info().episodes - 1);
  if (file.info().complete) {
    (void)file.final_levels();
    (void)file.champion();
  }
  (void)file.load_checkpoint();
  std::string source;
  (void)runfile::stored_levels(file, &source);

  std::unique_ptr<runfile::RunSetup> setup = runfile::rebuild_run(file);
  if (file.info().episodes > 0) {
    (void)runfile::replay_episode(file, *setup, 0, false);
    (void)runfile::replay_episode(file, *setup, 0, true);
  }
  std::ostringstream out, err;
  // evaluate re-plays the whole point set: only on the small sets of the
  // seeds (a damaged count may ask for 10^7 points, which is slow, not wrong).
  if (setup->rc.evaluation.test <= 64 && setup->rc.evaluation.validation <= 64) {
    runfile::EvaluateOptions ev;
    ev.run_file = path;
    ev.threads = 1;
    (void)runfile::evaluate_command(ev, out, err);
  }
  runfile::ExportOptions ex;
  ex.run_file = path;
  ex.dir = (dir / "minari").string();
  (void)runfile::export_minari_command(ex, out, err);
  fs::remove_all(ex.dir);

  // Last, as it rewrites the file: what --resume reads and cuts back.
  if (!file.info().complete) (void)file.resume();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const fs::path& dir = fuzz::scratch_dir();
  const std::string path = (dir / "run.h5").string();
  fuzz::write_file(path, fuzz::as_text(data, size));
  try {
    read_everything(path, dir);
  } catch (const std::runtime_error&) {
    // a message naming the file and what is wrong (sbb::ConfigError too)
  } catch (const std::out_of_range&) {
    // RunFile::episode's documented error
  }
  std::error_code ec;
  for (const char* suffix : {"", ".lock", ".alt", ".prev"}) fs::remove(path + suffix, ec);
  return 0;
}

// The files of an experiment folder beside experiment.db, one per run, so that runs computed
// anywhere (threads here, Slurm array tasks on other nodes) never write the database:
//   DIR/checkpoints/<phase>/<condition>/<student>/  a run in progress (run_checkpoint.hpp)
//   DIR/records/<phase>/<condition>/<student>.run   a finished run (store/record_codec.hpp)
//   DIR/errors/<phase>/<condition>/<student>.txt    the error that ended the run's last try
//   DIR/slurm/history.bin                           H as the database held it at submission
// A condition name is kept as is where it is made of letters, digits, '.', '_' and '-';
// other bytes are written %XX. Record files are imported into experiment.db idempotently
// (by `run`, `collect`, `report`, `status`) and kept: they are what a cluster node reads.
// Record files and the history snapshot are sealed (store/sealed_file.hpp) with a checksum and
// the experiment's identity: a damaged file, or one copied from another experiment, is refused
// by name (docs/reliability.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "metaacl/experiments/config.hpp"
#include "metaacl/store/experiment_store.hpp"

namespace metaacl {

// Whom a record file, a snapshot or a checkpoint is written for: config.identity, the hash of
// the configuration text the folder saved when it was made; for a configuration not read from a
// folder, the hash of the text a new folder would save (to_json), which is the same number.
std::uint64_t experiment_identity(const ExperimentConfig& config);

std::filesystem::path checkpoint_dir(const std::filesystem::path& dir, const store::RunKey& key);
std::filesystem::path record_file(const std::filesystem::path& dir, const store::RunKey& key);
std::filesystem::path error_file(const std::filesystem::path& dir, const store::RunKey& key);

// Written atomically (temporary file, fsync, rename), sealed for `identity`.
void write_record_file(const std::filesystem::path& dir, const store::RunRecord& record,
                       std::uint64_t identity);
// Throws InvalidArgument naming the file when it is not a whole, unchanged run record or was
// sealed for another identity. A record from before seals (legacy) is returned unchecked.
store::RunRecord read_record_file(const std::filesystem::path& path, std::uint64_t identity);
struct RecordFile {
  bool legacy = false;         // written before seals: no checksum, no identity
  std::uint64_t identity = 0;  // when sealed
  store::RunRecord record;
};
// The record and its seal, its identity not compared (throws as read_record_file otherwise).
RecordFile read_record_file_unchecked(const std::filesystem::path& path);
// The record files present for a phase, sorted.
std::vector<std::filesystem::path> record_files(const std::filesystem::path& dir,
                                                store::Phase phase);
// Imports the record files whose run the database lacks; returns how many. Every file is
// checked first (sealed for this experiment, or a legacy record of a run of its plan with that
// run's seed): one foreign or damaged file imports nothing. The second form opens
// DIR/experiment.db itself (not at all when DIR has no records folder) and reads the
// configuration from it.
int import_record_files(const std::filesystem::path& dir, store::ExperimentStore& store,
                        const ExperimentConfig& config);
int import_record_files(const std::filesystem::path& dir);

void write_error_file(const std::filesystem::path& dir, const store::RunKey& key,
                      const std::string& message);
std::optional<std::string> read_error_file(const std::filesystem::path& dir,
                                           const store::RunKey& key);

// H for a run that may not open the database: the snapshot taken at submission plus the
// trajectories of the classroom's record files (a record wins over the snapshot). The snapshot
// must exist (a missing one is an error saying to submit again, not an empty H), be sealed
// for this experiment, and be unchanged; a snapshot from before seals is refused (submitting
// again rewrites it).
std::filesystem::path history_snapshot(const std::filesystem::path& dir);
void write_history_snapshot(const std::filesystem::path& dir,
                            const std::vector<Trajectory>& trajectories, std::uint64_t identity);
std::vector<Trajectory> read_history_files(const std::filesystem::path& dir,
                                           const ExperimentConfig& config);

}  // namespace metaacl

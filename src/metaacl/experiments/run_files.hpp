// The files of an experiment folder beside experiment.db, one per run, so that runs computed
// anywhere (threads here, Slurm array tasks on other nodes) never write the database:
//   DIR/checkpoints/<phase>/<condition>/<student>/  a run in progress (run_checkpoint.hpp)
//   DIR/records/<phase>/<condition>/<student>.run   a finished run (store/record_codec.hpp)
//   DIR/errors/<phase>/<condition>/<student>.txt    the error that ended the run's last try
//   DIR/slurm/history.bin                           H as the database held it at submission
// A condition name is kept as is where it is made of letters, digits, '.', '_' and '-';
// other bytes are written %XX. Record files are imported into experiment.db idempotently
// (by `run`, `collect`, `report`, `status`) and kept: they are what a cluster node reads.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "metaacl/store/experiment_store.hpp"

namespace metaacl {

std::filesystem::path checkpoint_dir(const std::filesystem::path& dir, const store::RunKey& key);
std::filesystem::path record_file(const std::filesystem::path& dir, const store::RunKey& key);
std::filesystem::path error_file(const std::filesystem::path& dir, const store::RunKey& key);

// Written atomically (temporary file, fsync, rename).
void write_record_file(const std::filesystem::path& dir, const store::RunRecord& record);
// Throws InvalidArgument naming the file when it is not a whole run record.
store::RunRecord read_record_file(const std::filesystem::path& path);
// The record files present for a phase, sorted.
std::vector<std::filesystem::path> record_files(const std::filesystem::path& dir,
                                                const std::string& phase);
// Imports the record files whose run the database lacks; returns how many. The second form
// opens DIR/experiment.db itself (not at all when DIR has no records folder).
int import_record_files(const std::filesystem::path& dir, store::ExperimentStore& store);
int import_record_files(const std::filesystem::path& dir);

void write_error_file(const std::filesystem::path& dir, const store::RunKey& key,
                      const std::string& message);
std::optional<std::string> read_error_file(const std::filesystem::path& dir,
                                           const store::RunKey& key);

// H for a run that may not open the database: the snapshot taken at submission plus the
// trajectories of the classroom's record files (a record wins over the snapshot).
void write_history_snapshot(const std::filesystem::path& dir,
                            const std::vector<Trajectory>& trajectories);
std::vector<Trajectory> read_history_files(const std::filesystem::path& dir);

}  // namespace metaacl

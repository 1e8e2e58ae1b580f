// DIR/slurm/config.bin: the configuration text experiment.db saved when the folder was made,
// for the tasks of a cluster, which never open the database. Written at every submission,
// sealed (store/sealed_file.hpp) for the identity of that text; `run-task` reads its
// configuration from it, so config.resolved.yaml (written for people) decides nothing, and a
// record a task writes is sealed for the folder's own identity.
#pragma once

#include <filesystem>
#include <string>

#include "metaacl/experiments/config.hpp"

namespace metaacl {

std::filesystem::path config_snapshot(const std::filesystem::path& dir);

// Writes `saved_text` (ExperimentStore::config_json) atomically.
void write_config_snapshot(const std::filesystem::path& dir, const std::string& saved_text);

// The configuration of the snapshot, its identity set. Throws InvalidArgument naming the file
// when it is missing, not a regular file, damaged, or not a configuration.
ExperimentConfig read_config_snapshot(const std::filesystem::path& dir);

}  // namespace metaacl

// The commands of an experiment run on a cluster: `metaacl run-task` (one array task),
// `metaacl collect` (the final job) and `metaacl status` (anywhere, any time).
#pragma once

#include <CLI/CLI.hpp>

namespace metaacl::cli {

void register_cluster_commands(CLI::App& app);

}  // namespace metaacl::cli

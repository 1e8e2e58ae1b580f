// `metaacl train`: one student, one teacher, one seed; writes progress.csv and summary.json.
#pragma once

#include <CLI/CLI.hpp>

namespace metaacl::cli {

void register_train_command(CLI::App& app);

}  // namespace metaacl::cli

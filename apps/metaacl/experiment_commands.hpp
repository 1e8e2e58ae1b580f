// `metaacl run FILE.yaml --out DIR` and `metaacl report DIR`.
#pragma once

#include <CLI/CLI.hpp>

namespace metaacl::cli {

void register_experiment_commands(CLI::App& app);

}  // namespace metaacl::cli

// `metaacl render`, `metaacl env info` and `metaacl env rollout`: look at and measure the
// Box2D environments.
#pragma once

#include <CLI/CLI.hpp>

namespace metaacl::cli {

void register_env_commands(CLI::App& app);

}  // namespace metaacl::cli

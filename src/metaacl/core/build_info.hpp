// The version of metaacl and the commit a binary was built from (`metaacl --version`,
// `metaacl.__version__`, the saved results' provenance). Written at build time by
// cmake/build_info.cmake; the commit is "unknown" outside a git checkout and ends in "-dirty"
// when tracked files differed from it.
#pragma once

#include <string_view>

namespace metaacl {

std::string_view version();       // e.g. "0.1.0", the project() version of CMakeLists.txt
std::string_view build_commit();  // e.g. "f8a9491c0d2e", "f8a9491c0d2e-dirty" or "unknown"

}  // namespace metaacl

// fingerprint_hash: a stable 64-bit name of a text (FNV-1a), the same in every build and on
// every machine. It names what a file was written for (an experiment's saved configuration, a
// run), not a defence against forgery.
#pragma once

#include <cstdint>
#include <string_view>

namespace metaacl {

inline std::uint64_t fingerprint_hash(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;                               // FNV offset basis
  for (const unsigned char c : text) hash = (hash ^ c) * 0x100000001b3ULL;  // FNV prime
  return hash;
}

}  // namespace metaacl

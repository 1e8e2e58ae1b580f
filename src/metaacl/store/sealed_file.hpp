// A file the program writes and later trusts (a checkpoint's tape.bin, a run's record file, a
// history snapshot), sealed: a checksum of everything in it and the identity of what it was
// written for, so that a truncated, damaged or hand-edited file, or one copied in from another
// experiment, is refused instead of read.
//
//   offset 0   "MACLSEAL"      8 bytes, the seal's magic
//          8   version         u32 (1)
//         12   kind            u32: what the payload is (SealedKind)
//         16   identity        u64: whom it was written for (the caller's: a configuration hash)
//         24   payload size    u64
//         32   payload         what the file's own codec wrote (it keeps its own magic)
//   32 + size  checksum        u64: checksum64 of bytes [0, 32 + size)
// Little-endian, as the codecs. A file without the seal's magic is one written before seals
// existed (`legacy`): each reader decides whether such a file is still accepted
// (docs/reliability.md).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace metaacl::store {

enum class SealedKind : std::uint32_t {
  kTape = 1,
  kRunRecord = 2,
  kHistorySnapshot = 3,
  kConfigSnapshot = 4,
  kTeacherLog = 5,  // a Python teacher's pickled calls
};

// A 64-bit checksum over 8-byte words: per word h = ((h ^ w) * P) ^ (shift); every step is a
// bijection of h and of w, so a change of any one word always changes the result, and high
// bits feed low ones so that paired sign flips do not cancel. Not a defence against someone who
// forges a file on purpose (the seal would be recomputed); it catches damage and hand edits.
// tests/hostile_inputs.py restates it in Python.
std::uint64_t checksum64(std::span<const std::uint8_t> bytes);

std::vector<std::uint8_t> seal(SealedKind kind, std::uint64_t identity,
                               const std::vector<std::uint8_t>& payload);

struct Unsealed {
  bool legacy = false;         // no seal: the whole file is the payload, unchecked
  std::uint64_t identity = 0;  // when sealed
  std::vector<std::uint8_t> payload;
};

// Checks the seal: kind, size (against the header's), checksum. Throws StoreError saying which
// failed ("truncated: ...", "checksum mismatch: ..."); the caller adds the path. A file
// shorter than the magic or without it is returned as legacy.
Unsealed unseal(SealedKind kind, std::vector<std::uint8_t> bytes);

}  // namespace metaacl::store

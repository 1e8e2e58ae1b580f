// tape.bin, the file of a mid-run checkpoint that says what the checkpoint is (run_checkpoint.hpp)
//
//   version 2 (written since checksums, docs/reliability.md), sealed (store/sealed_file.hpp,
//   identity = fingerprint_hash(fingerprint)) around:
//     magic "MACLCKT1", u32 2, fingerprint, i64 steps, f64 wall time, u64 entries, entries...,
//     u64 files, then per file of the student's folder: its path below it, u64 size, u64 checksum
//   version 1 (before): the same without the seal and the file list; still read, unchecked.
//
// The file list binds the student's files (networks, replay buffer, counters) to the tape: a
// checkpoint whose student files were changed, removed, added or swapped for a FIFO or a link
// is refused before Student::load reads a byte of them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "metaacl/experiments/student_tape.hpp"

namespace metaacl {

struct TapeFile {
  std::string fingerprint;
  StudentTape tape;
  long long steps = 0;
  double wall_time_s = 0.0;
};

// The sealed version-2 bytes of tape.bin, listing every file under `student_dir`.
std::vector<std::uint8_t> encode_tape_file(const TapeFile& tape,
                                           const std::filesystem::path& student_dir);

// Reads and checks `path` (tape.bin) and the files of `student_dir` it lists. Throws
// store::StoreError saying what is wrong (truncated, checksum, a value out of range, a student
// file changed); InvalidArgument when `path` is not a regular file.
TapeFile read_tape_file(const std::filesystem::path& path,
                        const std::filesystem::path& student_dir);

}  // namespace metaacl

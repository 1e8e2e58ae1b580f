// A whole RunRecord as one binary blob: what a run computed on a cluster node writes as its
// result file (experiments/run_files.hpp), to be imported into experiment.db later.
// Layout: magic "MACLRUN1", version, then the record's fields in declaration order (counts
// before arrays, flags before optional parts), the trajectory as encode_trajectory's blob.
#pragma once

#include <cstdint>
#include <vector>

#include "metaacl/store/experiment_store.hpp"

namespace metaacl::store {

std::vector<std::uint8_t> encode_run_record(const RunRecord& record);
// Throws StoreError when the blob is truncated, has trailing bytes or is not a run record.
RunRecord decode_run_record(const std::vector<std::uint8_t>& blob);

std::vector<std::uint8_t> encode_samples(const std::vector<SampledTask>& samples);
std::vector<SampledTask> decode_samples(const std::vector<std::uint8_t>& blob);

}  // namespace metaacl::store

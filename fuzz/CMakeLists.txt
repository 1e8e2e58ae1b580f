# libFuzzer targets (clang only): build with
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DMETAACL_FUZZ=ON
#   cmake --build build-fuzz --target metaacl_fuzzers
# and run one as build-fuzz/fuzz/config_fuzz fuzz/corpus/config -max_total_time=600
# (scripts/fuzz runs them all). Every library is built with -fsanitize=fuzzer-no-link,address,
# undefined (the top-level CMakeLists), so the targets see inside them.
set(fuzzers config_fuzz codec_fuzz history_fuzz)
foreach(name IN LISTS fuzzers)
  add_executable(${name} ${name}.cpp)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(config_fuzz PRIVATE metaacl_experiments)
target_link_libraries(codec_fuzz PRIVATE metaacl_store metaacl_students)
target_link_libraries(history_fuzz PRIVATE metaacl_experiments)
add_custom_target(metaacl_fuzzers DEPENDS ${fuzzers})

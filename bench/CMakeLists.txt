# Benchmarks: speed and memory, side by side with the reference implementations.
add_executable(gmm_select gmm_select.cpp)
target_link_libraries(gmm_select PRIVATE metaacl)
target_compile_definitions(gmm_select PRIVATE METAACL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(toy_run toy_run.cpp)
target_link_libraries(toy_run PRIVATE metaacl)
add_executable(box2d_step box2d_step.cpp)
target_link_libraries(box2d_step PRIVATE metaacl)

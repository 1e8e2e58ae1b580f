# The library: every .cpp below this folder except the *_test.cpp files.
file(GLOB_RECURSE metaacl_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(metaacl_tests ${metaacl_sources})
list(FILTER metaacl_sources EXCLUDE REGEX "_test\\.cpp$")
list(FILTER metaacl_tests INCLUDE REGEX "_test\\.cpp$")

add_library(metaacl STATIC ${metaacl_sources})
# The GMM kernels: selects and sums over points vectorise only with these (results stay
# deterministic for a given binary; only the order of the additions changes).
set_source_files_properties(gmm/vector_exp.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
set_source_files_properties(gmm/point_block.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-trapping-math;-fno-signed-zeros;-fassociative-math")
target_include_directories(metaacl PUBLIC ${PROJECT_SOURCE_DIR}/src)
# libtorch's headers are not warning-clean: include them as system headers.
target_include_directories(metaacl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
target_link_libraries(metaacl PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json Threads::Threads
                      SQLite::SQLite3 yaml-cpp Boost::headers PkgConfig::CAIRO box2d::box2d
                      ${TORCH_LIBRARIES})

if(METAACL_BUILD_TESTS)
  add_executable(metaacl_tests ${metaacl_tests})
  target_link_libraries(metaacl_tests PRIVATE metaacl GTest::gtest_main)
  target_compile_definitions(metaacl_tests PRIVATE METAACL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(metaacl_tests DISCOVERY_TIMEOUT 60)
endif()

# One static library per module, each linking only what its code includes, so the module graph
# (docs/design.md) is written here and enforced by the linker. The SAC students are a shared
# library of their own, libmetaacl_drl.so, the only one linking libtorch: programs open it on
# the first Box2D student (students/drl_plugin.hpp).
#
# Headers: a module's headers are its interface, except those in an internal/ folder, which only
# the module's own sources and tests include (the tests of tests/ too); another module, apps/,
# python/src/ or bench/ including one is a layering error. So far only students/sac/ has one.
#
# metaacl_module(NAME DIRS... [LINK targets...]) builds metaacl_NAME from the .cpp files
# directly in DIRS (tests excluded) and, when any *_test.cpp is there, the test program
# metaacl_NAME_tests.
function(metaacl_module name)
  cmake_parse_arguments(PARSE_ARGV 1 MODULE "" "" "DIRS;SOURCES;LINK")
  set(sources ${MODULE_SOURCES})
  set(tests "")
  foreach(dir IN LISTS MODULE_DIRS)
    file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    set(dir_tests ${dir_sources})
    list(FILTER dir_sources EXCLUDE REGEX "_test\\.cpp$")
    list(FILTER dir_tests INCLUDE REGEX "_test\\.cpp$")
    list(APPEND sources ${dir_sources})
    list(APPEND tests ${dir_tests})
  endforeach()
  add_library(metaacl_${name} STATIC ${sources})
  target_include_directories(metaacl_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(metaacl_${name} PUBLIC ${MODULE_LINK})
  set(metaacl_${name}_tests "${tests}" PARENT_SCOPE)
endfunction()

# metaacl_module_tests(NAME [LINK targets...]): the module's tests, one ctest per test case.
function(metaacl_module_tests name)
  if(NOT METAACL_BUILD_TESTS OR NOT metaacl_${name}_tests)
    return()
  endif()
  cmake_parse_arguments(PARSE_ARGV 1 TESTS "" "" "LINK")
  add_executable(metaacl_${name}_tests ${metaacl_${name}_tests})
  target_link_libraries(metaacl_${name}_tests PRIVATE metaacl_${name} ${TESTS_LINK} GTest::gtest_main)
  target_compile_definitions(metaacl_${name}_tests PRIVATE METAACL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(metaacl_${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

# The version and commit of the build (core/build_info.hpp), rewritten at every build by
# cmake/build_info.cmake only when they change.
set(build_info_cpp ${PROJECT_BINARY_DIR}/generated/build_info.cpp)
set(build_info_command ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${build_info_cpp}
    -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake)
execute_process(COMMAND ${build_info_command})
add_custom_target(metaacl_build_info COMMAND ${build_info_command} BYPRODUCTS ${build_info_cpp}
                  COMMENT "build_info.cpp: version and commit")
metaacl_module(core DIRS core SOURCES ${build_info_cpp} LINK Eigen3::Eigen fmt::fmt)
add_dependencies(metaacl_core metaacl_build_info)
metaacl_module(stats DIRS stats LINK metaacl_core Boost::headers)
metaacl_module(gmm DIRS gmm LINK metaacl_core Threads::Threads)
metaacl_module(teachers DIRS teachers LINK metaacl_gmm nlohmann_json::nlohmann_json)
metaacl_module(meta DIRS meta LINK metaacl_teachers)
# CMake 4 names SQLite's target SQLite3::SQLite3 (the old name is deprecated there).
if(TARGET SQLite3::SQLite3)
  set(sqlite_target SQLite3::SQLite3)
else()
  set(sqlite_target SQLite::SQLite3)
endif()
metaacl_module(store DIRS store LINK metaacl_meta ${sqlite_target})
metaacl_module(plot DIRS plot LINK fmt::fmt PkgConfig::CAIRO)
metaacl_module(envs DIRS envs LINK metaacl_core)
metaacl_module(envs_toy DIRS envs/toy LINK metaacl_envs)
metaacl_module(envs_box2d DIRS envs/box2d LINK metaacl_envs box2d::box2d PkgConfig::CAIRO)
# The files directly under students/, each in one list: the students every program may build (the
# toy's, the loader of the DRL ones, and the pieces of those that need no libtorch: the test sets;
# the replay buffer is in students/replay/), the DRL student of libmetaacl_drl.so, and their
# tests. A file in none of them stops the configuration, so none can be built into nothing.
set(students_sources student.cpp toy_student.cpp drl_loader.cpp drl_test_sets.cpp)
set(students_test_sources drl_test_sets_test.cpp drl_loader_test.cpp)
set(drl_student_sources drl_student.cpp drl_plugin.cpp)
set(drl_student_test_sources drl_student_test.cpp)
file(GLOB students_top RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/students CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/students/*.cpp)
foreach(file IN LISTS students_top)
  if(NOT file IN_LIST students_sources AND NOT file IN_LIST students_test_sources AND
     NOT file IN_LIST drl_student_sources AND NOT file IN_LIST drl_student_test_sources)
    message(FATAL_ERROR "src/metaacl/students/${file} is in no library: add it to one of the "
                        "students lists in src/metaacl/CMakeLists.txt")
  endif()
endforeach()
list(TRANSFORM students_sources PREPEND students/)
list(TRANSFORM students_test_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/students/)
list(TRANSFORM drl_student_sources PREPEND students/)
list(TRANSFORM drl_student_test_sources PREPEND students/)
metaacl_module(students DIRS students/replay SOURCES ${students_sources}
               LINK metaacl_envs_toy ${CMAKE_DL_LIBS})
list(APPEND metaacl_students_tests ${students_test_sources})
target_compile_definitions(metaacl_students PRIVATE
                           METAACL_DRL_BUILD_PATH="${PROJECT_BINARY_DIR}/libmetaacl_drl.so"
                           METAACL_DRL_INSTALL_PATH="${CMAKE_INSTALL_FULL_LIBDIR}/libmetaacl_drl.so")
metaacl_module(experiments DIRS experiments
               LINK metaacl_store metaacl_stats metaacl_plot metaacl_students metaacl_envs_box2d
                    nlohmann_json::nlohmann_json yaml-cpp Threads::Threads)

# students/sac/ is exactly libmetaacl_drl.so: every .cpp under it (internal/ included) is globbed
# into the library, or into metaacl_drl_tests when it is a *_test.cpp, so none added there can
# be left out of both. What SAC uses without libtorch lives outside it (students/replay/, in
# metaacl_students).
set(sac_dir ${CMAKE_CURRENT_SOURCE_DIR}/students/sac)
file(GLOB_RECURSE drl_sac_sources CONFIGURE_DEPENDS ${sac_dir}/*.cpp)
set(drl_sac_tests ${drl_sac_sources})
list(FILTER drl_sac_sources EXCLUDE REGEX "_test\\.cpp$")
list(FILTER drl_sac_tests INCLUDE REGEX "_test\\.cpp$")

if(METAACL_BUILD_DRL)
  # The c10 library of the libtorch libmetaacl_drl.so links: the loader refuses a process that
  # has loaded another (drl_loader.cpp).
  find_library(METAACL_TORCH_C10 c10 HINTS ${TORCH_INSTALL_PREFIX}/lib REQUIRED)
  file(REAL_PATH ${METAACL_TORCH_C10} torch_c10_real)
  target_compile_definitions(metaacl_students PRIVATE METAACL_DRL_TORCH_C10="${torch_c10_real}")
  # libmetaacl_drl.so: every .cpp under students/sac/ (SAC), the DRL student and its plugin
  # entry point.
  add_library(metaacl_drl SHARED ${drl_sac_sources} ${drl_student_sources})
  target_include_directories(metaacl_drl PUBLIC ${PROJECT_SOURCE_DIR}/src)
  # Adam's loop vectorises only when √ may skip errno (it is never negative there).
  set_source_files_properties(students/sac/fused_adam.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
  # libtorch's headers are not warning-clean: include them as system headers.
  target_include_directories(metaacl_drl SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  # oneDNN (the one libtorch itself links) runs the SAC update's matrix products (sac/matmul.cpp).
  target_link_libraries(metaacl_drl PUBLIC metaacl_students metaacl_envs_box2d
                        PRIVATE ${TORCH_LIBRARIES} DNNL::dnnl)
  set_target_properties(metaacl_drl PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  install(TARGETS metaacl_drl LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

metaacl_module_tests(core)
metaacl_module_tests(stats)
metaacl_module_tests(gmm)
metaacl_module_tests(teachers)
metaacl_module_tests(meta)
metaacl_module_tests(store)
metaacl_module_tests(plot)
metaacl_module_tests(envs_toy)
metaacl_module_tests(envs_box2d)
metaacl_module_tests(students LINK metaacl_envs_box2d)
if(TARGET metaacl_students_tests)
  # PyPI's PyTorch in the project's .venv, for the loader's one-libtorch test.
  file(GLOB foreign_c10 ${PROJECT_SOURCE_DIR}/.venv/lib/python3*/site-packages/torch/lib/libc10.so)
  if(foreign_c10)
    list(GET foreign_c10 0 foreign_c10)
    target_compile_definitions(metaacl_students_tests PRIVATE METAACL_FOREIGN_C10="${foreign_c10}")
  endif()
endif()
metaacl_module_tests(experiments)
if(TARGET metaacl_experiments_tests)
  add_dependencies(metaacl_experiments_tests metaacl_drl)  # its DRL tests open the library
endif()
if(METAACL_BUILD_TESTS)
  add_executable(metaacl_drl_tests ${drl_student_test_sources} ${drl_sac_tests})
  target_include_directories(metaacl_drl_tests SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
  target_link_libraries(metaacl_drl_tests PRIVATE metaacl_drl ${TORCH_LIBRARIES} GTest::gtest_main)
  gtest_discover_tests(metaacl_drl_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS drl)
  # Three SAC updates recomputed by an independent PyTorch implementation (python3-torch).
  add_executable(sac_trace ${PROJECT_SOURCE_DIR}/tests/sac_trace.cpp)
  target_link_libraries(sac_trace PRIVATE metaacl_drl nlohmann_json::nlohmann_json)
  set_target_properties(sac_trace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_test(NAME sac_reference
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/sac_reference.py $<TARGET_FILE:sac_trace>)
  set_tests_properties(sac_reference PROPERTIES LABELS drl)
endif()

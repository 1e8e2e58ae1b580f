# Benchmarks: speed and memory, side by side with the reference implementations. Each links
# only the modules it uses.
function(metaacl_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE METAACL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

metaacl_bench(gmm_select metaacl_gmm)
metaacl_bench(toy_run metaacl_experiments)
metaacl_bench(box2d_step metaacl_envs_box2d)
metaacl_bench(sac_step metaacl_drl ${TORCH_LIBRARIES})  # its GEMM bound times torch::mm
target_include_directories(sac_step SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
metaacl_bench(sac_flat_walker metaacl_drl)
metaacl_bench(in_r_prior metaacl_experiments)
metaacl_bench(checkpoint_cost metaacl_drl metaacl_experiments)
metaacl_bench(walker_curves metaacl_plot fmt::fmt)
metaacl_bench(teacher_cost metaacl_experiments fmt::fmt)
if(METAACL_BUILD_TESTS)
  # Every registered teacher runs on both spaces and scores there what train_student scores.
  add_test(NAME teacher_cost_check
           COMMAND teacher_cost --episodes 1000 --classroom 4 --spaces toy,synthetic-5 --check)
  set_tests_properties(teacher_cost_check PROPERTIES LABELS integration)
endif()

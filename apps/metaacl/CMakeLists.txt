add_executable(metaacl_cli main.cpp progress.cpp train_command.cpp experiment_commands.cpp
               env_commands.cpp interrupt.cpp cluster_commands.cpp cli_checks.cpp)
target_link_libraries(metaacl_cli PRIVATE metaacl_experiments CLI11::CLI11)
set_target_properties(metaacl_cli PROPERTIES OUTPUT_NAME metaacl RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(TARGET metaacl_drl)
  add_dependencies(metaacl_cli metaacl_drl)  # opened at the first Box2D student
endif()
install(TARGETS metaacl_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

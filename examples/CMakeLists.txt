# Programs a user can copy: each links only the metaacl libraries it needs.
add_executable(own_loop own_loop.cpp)
target_link_libraries(own_loop PRIVATE metaacl_teachers)

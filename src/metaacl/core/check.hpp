// METAACL_CHECK(condition, message): an internal invariant, true whatever the user gives. A
// failure is a bug in metaacl: it prints where and aborts, in every build type (the checks
// are cheap). What a user can fix is an InvalidArgument (error.hpp) naming the value instead.
#pragma once

#include <cstdio>
#include <cstdlib>

#define METAACL_CHECK(condition, message)                                                    \
  do {                                                                                       \
    if (!(condition)) {                                                                      \
      std::fprintf(stderr, "metaacl internal error at %s:%d: %s (%s)\n", __FILE__, __LINE__, \
                   message, #condition);                                                     \
      std::abort();                                                                          \
    }                                                                                        \
  } while (false)

# What configure needs, each with the Debian package that provides it (what scripts/install-deps
# installs): a missing one stops configure with one line naming that package, instead of CMake's
# search report.
#   metaacl_require(PACKAGE DEBIAN_PACKAGE [find_package arguments...])
#   metaacl_missing(WHAT DEBIAN_PACKAGE): the error itself, for other kinds of search.
function(metaacl_missing what debian)
  message(FATAL_ERROR "metaacl: ${what} was not found; Debian's ${debian} provides it: run "
                      "scripts/install-deps (or apt-get install ${debian})")
endfunction()

macro(metaacl_require package debian)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    metaacl_missing("the CMake package ${package}" ${debian})
  endif()
endmacro()

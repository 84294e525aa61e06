# Writes the engine's Version.hpp with the git commit of the source tree (run at every build by the
# edwards_version target, not only at configure time: a rebuild after a commit records the new hash).
# configure_file rewrites the header only when its text changes, so a build at the same commit
# recompiles nothing. "-dirty" marks a tree whose tracked files differ from the commit; "unknown" a
# tree that is not a git checkout (a tarball).
# Inputs: SRC (source dir), IN (Version.hpp.in), OUT (the header), PROJECT_VERSION.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SRC} RESULT_VARIABLE rc
  OUTPUT_VARIABLE EDWARDS_GIT_HASH OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rc EQUAL 0 OR NOT EDWARDS_GIT_HASH)
  set(EDWARDS_GIT_HASH "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD --
    WORKING_DIRECTORY ${SRC} RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty EQUAL 1)
    string(APPEND EDWARDS_GIT_HASH "-dirty")
  endif()
endif()
configure_file(${IN} ${OUT} @ONLY)

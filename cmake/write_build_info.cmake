# Writes build_info.h with the revision of the source tree NOW (run at every build, not
# only at configure time: a binary rebuilt after a commit or an edit must not claim the
# revision it was configured at): the last commit that changed the sources the binaries
# are built from, so a commit of results or docs alone leaves the binaries' revision (and
# the run files, which record it) unchanged. "-dirty" marks uncommitted changes to those
# sources (not to results/ or docs/).
# The header is replaced only when its text changes, so an unchanged tree rebuilds nothing.
# Inputs: SRC (source dir), IN (template), OUT (header), PROJECT_VERSION.
execute_process(COMMAND git log -1 --format=%h --abbrev=12 -- CMakeLists.txt cmake engine analysis
  WORKING_DIRECTORY ${SRC}
  OUTPUT_VARIABLE JAMMAP_GIT_SHA OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT JAMMAP_GIT_SHA)
  set(JAMMAP_GIT_SHA "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no -- CMakeLists.txt cmake engine analysis
    WORKING_DIRECTORY ${SRC}
    OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    string(APPEND JAMMAP_GIT_SHA "-dirty")
  endif()
endif()
configure_file(${IN} ${OUT}.new @ONLY)
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OUT}.new ${OUT})
file(REMOVE ${OUT}.new)

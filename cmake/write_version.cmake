# Writes version.hpp with the current `git describe`, at build time, touching the file only when the
# text changes (so a commit does not force a rebuild of everything, only of what includes it).
# Inputs: SRC (source dir), OUT (header path), VERSION (project version).
set(hash "unknown")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SRC}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE h OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND NOT h STREQUAL "")
    set(hash "${h}")
  endif()
endif()
set(text "// Generated at build time by cmake/write_version.cmake: do not edit.
#pragma once

namespace freeflight {
/// Semantic version of this build.
inline constexpr const char* kVersion = \"${VERSION}\";
/// `git describe --always --dirty` of the source tree when it was built (\"unknown\" outside a checkout).
inline constexpr const char* kGitHash = \"${hash}\";
}  // namespace freeflight
")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()

# Writes a version function into a source file at every build, touching the file only when its text
# changes, so that an unchanged version relinks nothing. The version names the code in PATHS (a
# '|'-separated list of paths under SOURCE_DIR): in a git checkout, git describe of the last commit
# that changed them, "-dirty" if they have uncommitted changes; outside one (a release tarball, a
# copied tree), "src-" and the first 16 hex digits of a SHA-256 over those files' paths and
# contents, so that a checkpoint is still refused across different code.
#   -DSOURCE_DIR=… -DOUTPUT=… -DPATHS=a|b -DHEADER=x.hpp -DFUNCTION=ns::name
string(REPLACE "|" ";" paths "${PATHS}")
execute_process(COMMAND git rev-parse --is-inside-work-tree
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE not_git OUTPUT_QUIET ERROR_QUIET)
if(NOT not_git)
  execute_process(COMMAND git log -1 --format=%H -- ${paths}
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(commit)
  execute_process(COMMAND git describe --always --tags ${commit}
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  execute_process(COMMAND git status --porcelain -- ${paths}
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE changes OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(changes)
    set(version "${version}-dirty")
  endif()
else()
  set(files)
  foreach(p ${paths})
    if(IS_DIRECTORY ${SOURCE_DIR}/${p})
      file(GLOB_RECURSE found RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/${p}/*)
      list(APPEND files ${found})
    elseif(EXISTS ${SOURCE_DIR}/${p})
      list(APPEND files ${p})
    endif()
  endforeach()
  list(SORT files)
  set(digest "")
  foreach(f ${files})
    file(SHA256 ${SOURCE_DIR}/${f} h)
    string(APPEND digest "${f} ${h}\n")
  endforeach()
  string(SHA256 whole "${digest}")
  string(SUBSTRING ${whole} 0 16 short)
  set(version "src-${short}")
endif()
if(NOT version)
  set(version "unknown")
endif()
string(REGEX REPLACE "::[^:]+$" "" namespace "${FUNCTION}")
string(REGEX REPLACE "^.*::" "" name "${FUNCTION}")
set(text "// Generated at build time by common/version.cmake.\n#include \"${HEADER}\"\nstd::string ${namespace}::${name}() { return \"${version}\"; }\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUTPUT} "${text}")
endif()

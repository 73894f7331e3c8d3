# Writes the engine's version into a source file at every build, touching the file only when the
# text changes. The version names the engine's own code: git describe of the last commit that
# changed engine/, common/ or the top CMakeLists.txt, "-dirty" if those have uncommitted changes.
# So a commit elsewhere (analysis, study, docs) leaves the binary alone, and make does not rerun
# every simulation for it; a change of the engine always shows in the version.
set(paths engine common CMakeLists.txt)
execute_process(COMMAND git log -1 --format=%H -- ${paths}
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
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
endif()
if(NOT version)
  set(version "unknown")
endif()
set(text "// Generated at build time by engine/version.cmake.\n#include \"run_file.hpp\"\nstd::string edmd::engine_version() { return \"${version}\"; }\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
endif()
if(NOT "${old}" STREQUAL "${text}")
  file(WRITE ${OUTPUT} "${text}")
endif()

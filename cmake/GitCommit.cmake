# Script mode (cmake -P), run on every build by the rotbench_git_commit target: writes OUT, a
# header defining ROTBENCH_GIT_COMMIT as the commit the build's sources are (short hash, with
# "-dirty" when tracked files under SOURCE_DIR differ from it, other than what runs write and
# what documents them: results/, docs/, README.md and CHANGELOG.md, as scripts/committed-tree.sh
# has it, so that remaking one report does not make the next one's commit dirty), or COMMIT when given (a build
# from `git archive`, which has no history: scripts/ci-gate.sh), or "unknown"; and
# ROTBENCH_VERSION as VERSION, the project's. The file is rewritten only when the text changes,
# so an unchanged commit recompiles nothing.
if(COMMIT)
  set(commit "${COMMIT}")
else()
  execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                  RESULT_VARIABLE failed)
  if(failed OR commit STREQUAL "")
    set(commit "unknown")
  else()
    execute_process(COMMAND git status --porcelain --untracked-files=no -- .
                            :!results :!docs :!README.md :!CHANGELOG.md
                    WORKING_DIRECTORY "${SOURCE_DIR}" OUTPUT_VARIABLE changes ERROR_QUIET)
    if(NOT changes STREQUAL "")
      string(APPEND commit "-dirty")
    endif()
  endif()
endif()
set(text "#pragma once\n#define ROTBENCH_GIT_COMMIT \"${commit}\"\n#define ROTBENCH_VERSION \"${VERSION}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()

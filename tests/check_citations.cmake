# Run by ctest (`citations`): no tracked file links to or cites a file outside the repository.
# A user of the repository has only the repository: the model is docs/model.md, the formats
# docs/files.md, the reference data tests/reference/. Fails, naming file:line, on
#   - a citation of the notes that lived outside it (the names in `needles` below: the model and
#     interface notes, the shared folder, the paper's OCR file),
#   - a Markdown link whose target is an absolute path or leaves the repository (`../..`).
# tests/reference/ is left out: it holds reference data copied as it came, with its own
# PROVENANCE.md. scripts/cite-docs.sh (which rewrites the old citations) and this file name the
# patterns themselves and are left out too.
#
#   cmake -DSOURCE=<tree> -P check_citations.cmake
# The tracked files of SOURCE (git ls-files), or every file under it when it is not a git tree
# (check_citations_selftest.cmake plants citations in such a tree).
cmake_minimum_required(VERSION 3.16)
if(NOT SOURCE)
  message(FATAL_ERROR "check_citations: -DSOURCE=<source tree> is required")
endif()
get_filename_component(SOURCE "${SOURCE}" ABSOLUTE)

# Built from pieces, so that this file's own text does not cite them.
set(md ".md")
set(needles "MODEL${md}" "INTERFACE${md}" "DESIGN-NEXT${md}" "PERFORMANCE-NOTES${md}" "STYLE${md}"
            "../shared" "/work/shared" "shared/reference/" "shared/seed" "seed/000_")

set(files "")
if(EXISTS "${SOURCE}/.git")
  execute_process(COMMAND git -C "${SOURCE}" ls-files RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_citations: git ls-files failed in ${SOURCE}: ${err}")
  endif()
  string(REPLACE "\n" ";" files "${out}")
else()
  file(GLOB_RECURSE all RELATIVE "${SOURCE}" "${SOURCE}/*")
  foreach(f IN LISTS all)
    if(NOT f MATCHES "^(build[^/]*|\\.git)/")
      list(APPEND files "${f}")
    endif()
  endforeach()
endif()

set(problems "")
set(count 0)
set(checked 0)
foreach(f IN LISTS files)
  if(f STREQUAL "" OR f MATCHES "^tests/reference/" OR f STREQUAL "scripts/cite-docs.sh" OR
     f STREQUAL "tests/check_citations.cmake" OR f MATCHES "\\.(png|gif|jpg|jpeg|pdf|ico|bin)$")
    continue()
  endif()
  if(NOT EXISTS "${SOURCE}/${f}" OR IS_DIRECTORY "${SOURCE}/${f}")
    continue()
  endif()
  file(READ "${SOURCE}/${f}" text)
  math(EXPR checked "${checked} + 1")
  # citations: every occurrence of each needle, with its line
  foreach(needle IN LISTS needles)
    set(rest "${text}")
    set(offset 0)
    string(FIND "${rest}" "${needle}" at)
    while(at GREATER -1)
      math(EXPR pos "${offset} + ${at}")
      string(SUBSTRING "${text}" 0 ${pos} before)
      string(REGEX MATCHALL "\n" breaks "${before}")
      list(LENGTH breaks line)
      math(EXPR line "${line} + 1")
      string(APPEND problems "\n  ${f}:${line}: cites ${needle}, which is not in the repository")
      math(EXPR count "${count} + 1")
      string(LENGTH "${needle}" n)
      math(EXPR skip "${at} + ${n}")
      string(SUBSTRING "${rest}" ${skip} -1 rest)
      math(EXPR offset "${offset} + ${skip}")
      string(FIND "${rest}" "${needle}" at)
    endwhile()
  endforeach()
  # Markdown links that leave the repository
  if(f MATCHES "\\.md$")
    get_filename_component(dir "${SOURCE}/${f}" DIRECTORY)
    # "](" marked first: a list element holding an unbalanced ] would swallow the ; after it
    string(REPLACE "](" "<link>(" marked "${text}")
    string(REGEX MATCHALL "<link>\\([^) ]+\\)" links "${marked}")
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^<link>\\(([^) ]+)\\)$" "\\1" target "${link}")
      if(target MATCHES "^[a-zA-Z][a-zA-Z0-9+.-]*:" OR target MATCHES "^#")
        continue() # a URL or an anchor of the same page
      endif()
      string(REGEX REPLACE "#.*$" "" path "${target}")
      set(outside FALSE)
      if(path MATCHES "^/")
        set(outside TRUE)
      else()
        get_filename_component(resolved "${dir}/${path}" ABSOLUTE)
        string(LENGTH "${SOURCE}/" n)
        string(SUBSTRING "${resolved}/" 0 ${n} head)
        if(NOT head STREQUAL "${SOURCE}/")
          set(outside TRUE)
        endif()
      endif()
      if(outside)
        string(FIND "${text}" "](${target})" at)
        string(SUBSTRING "${text}" 0 ${at} before)
        string(REGEX MATCHALL "\n" breaks "${before}")
        list(LENGTH breaks line)
        math(EXPR line "${line} + 1")
        string(APPEND problems "\n  ${f}:${line}: links to ${target}, outside the repository")
        math(EXPR count "${count} + 1")
      endif()
    endforeach()
  endif()
endforeach()

if(count GREATER 0)
  message(FATAL_ERROR "check_citations: ${count} link(s) or citation(s) of files outside the repository "
                      "(the model is docs/model.md, the formats docs/files.md, the reference data "
                      "tests/reference/; scripts/cite-docs.sh rewrites the old names):${problems}")
endif()
message(STATUS "check_citations: ${checked} files, no link or citation outside the repository")

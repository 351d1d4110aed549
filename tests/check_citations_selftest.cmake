# Run by ctest (`citations_refuses`): check_citations.cmake must fail on what it is there to
# refuse (a check that cannot fail checks nothing). Builds a small tree in WORK (not a git tree:
# every file is checked) that passes, then plants one citation or link at a time and requires the
# check to fail naming the file and line.
# Variables: SOURCE (the source dir), WORK (a scratch dir).
set(check ${SOURCE}/tests/check_citations.cmake)
# the names built from pieces, as in the check, so that this file does not cite them itself
set(md ".md")
set(up "..")
set(shared "shared")
set(seed "seed")

function(run_check dir out_rc out_text)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE=${dir} -P ${check} RESULT_VARIABLE rc OUTPUT_VARIABLE o
                  ERROR_VARIABLE e)
  set(${out_rc} ${rc} PARENT_SCOPE)
  set(${out_text} "${o}${e}" PARENT_SCOPE)
endfunction()

function(clean_tree dir)
  file(REMOVE_RECURSE ${dir})
  file(WRITE ${dir}/README.md "# A project\n\nSee [the model](docs/model.md), section 3, and [a site](https://example.org/x.md).\n")
  file(WRITE ${dir}/docs/model.md "# Model\n\nBack to the [README](../README.md#a-project); [here](#model).\n")
  file(WRITE ${dir}/include/a.hpp "/// \\file a.hpp\n/// docs/model.md section 7; a; semicolon.\n")
  # tests/reference/ keeps copied data as it came
  file(WRITE ${dir}/tests/reference/README.md "Copied from ${up}/${shared}/reference/; see MODEL${md} section 12.\n")
endfunction()

clean_tree(${WORK}/clean)
run_check(${WORK}/clean rc text)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the clean tree fails the citation check:\n${text}")
endif()

# case name | file | its text | a regex the message must match
set(cases
    "model_note|include/b.hpp|// line 1\\n/// the mass matrix (MODEL${md} section 6)\\n|include/b.hpp:2: cites MODEL\\.md"
    "interface_note|docs/x.md|\\n\\n\\nAs INTERFACE${md} \"Scenario file\" says\\n|docs/x.md:4: cites INTERFACE\\.md"
    "shared_folder|python/p.py|\"\"\"The paper, ${up}/${shared}/${seed}/000_1.txt\"\"\"\\n|python/p.py:1: cites \\.\\./shared"
    "absolute_link|docs/y.md|see [the notes](/work/notes/a.md)\\n|docs/y.md:1: links to /work/notes/a\\.md, outside"
    "escaping_link|docs/z.md|ok\\n[up](../../elsewhere/b.md#s)\\n|docs/z.md:2: links to \\.\\./\\.\\./elsewhere/b\\.md#s, outside"
    "after_good_links|docs/w.md|[in](model.md) and [out](../x.md) are fine,\\nso is [this](#w)\\n\\n[but](/etc/notes.md)\\n|docs/w.md:4: links to /etc/notes\\.md, outside")
foreach(c ${cases})
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 name)
  list(GET parts 1 file)
  list(GET parts 2 body)
  list(GET parts 3 expect)
  string(REPLACE "\\n" "\n" body "${body}")
  clean_tree(${WORK}/${name})
  file(WRITE ${WORK}/${name}/${file} "${body}")
  run_check(${WORK}/${name} rc text)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${name}: the check passed a tree with ${file} reading:\n${body}")
  endif()
  if(NOT text MATCHES "${expect}")
    message(FATAL_ERROR "${name}: the check failed without naming '${expect}':\n${text}")
  endif()
  message(STATUS "${name}: refused as expected")
endforeach()
file(REMOVE_RECURSE ${WORK})

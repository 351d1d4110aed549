#!/usr/bin/env bash
# Rewrites the citations of the reference notes that lived outside the repository (MODEL.md and
# INTERFACE.md in ../shared/, the copy of the reference data in shared/reference/) into the
# project's own pages:
#   MODEL.md        -> docs/model.md    (the same section numbers, 1-17)
#   INTERFACE.md    -> docs/files.md    (the same section names: "Stepper drives", ...)
#   shared/reference/ -> tests/reference/ (the copied reference data, tests/reference/PROVENANCE.md)
# Inside docs/ the pages are named without the folder (model.md, files.md), as links there are.
# Idempotent: run it again after merging a branch that still cites the old names; then run
# `ctest -R citations` (tests/check_citations.cmake), which names anything left.
#
# Usage: scripts/cite-docs.sh    (from anywhere; edits the tracked files in place, then
#        clang-formats the C++ files it changed)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

pattern='MODEL\.md|INTERFACE\.md|shared/reference/|\.\./shared/'
# Tracked text files that cite them; tests/reference/ keeps its copied files as they came, and
# this script and the check name the patterns themselves.
mapfile -t files < <(git grep -lI -E "$pattern" -- . ':!tests/reference/' ':!scripts/cite-docs.sh' \
  ':!tests/check_citations.cmake' || true)
[ "${#files[@]}" -gt 0 ] || { echo "cite-docs: nothing to rewrite"; exit 0; }

cpp=()
for f in "${files[@]}"; do
  case "$f" in
  docs/*/*) prefix=docs/ ;; # a file below docs/ (docs/tools/) cites from the root
  docs/*) prefix= ;;        # a page of docs/: its neighbours by name
  *) prefix=docs/ ;;
  esac
  sed -i -E \
    -e 's#(\.\./)?shared/reference/#tests/reference/#g' \
    -e 's#\.\./shared/##g' \
    -e "s#MODEL\\.md#${prefix}model.md#g" \
    -e "s#INTERFACE\\.md#${prefix}files.md#g" \
    "$f"
  case "$f" in *.cpp | *.hpp) cpp+=("$f") ;; esac
done
# the longer names may push a comment past the column limit
if [ "${#cpp[@]}" -gt 0 ]; then clang-format -i "${cpp[@]}"; fi
echo "cite-docs: rewrote ${#files[@]} files"

#!/usr/bin/env bash
# Self-test of scripts/check_docs.sh on made-up repositories in a temporary directory: a stale
# mapping version, a newer schema version, a forbidden reference and a marked older version,
# a layout table that disagrees with the tree, each with the file:line the check must print;
# clean docs and generated sections must pass.
#   bash tests/docs_check_selftest.sh REPO_ROOT
set -u
check="$1/scripts/check_docs.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "docs_check_selftest: $*" >&2; failures=$((failures + 1)); }

make_repo() {  # make_repo DIR: headers with schema 1, mapping 3, manifest 1
  mkdir -p "$1/docs" "$1/lib"
  printf 'inline constexpr int kSchemaVersion = 1;\ninline constexpr int kMappingVersion = 3;\ninline constexpr int kManifestVersion = 1;\n' \
    >"$1/lib/lut_file.hpp"
}
expect() {  # expect DIR RC PATTERN...: run the check, compare the exit status, grep its output
  local dir=$1 rc=$2 out got p; shift 2
  out=$(bash "$check" "$dir" 2>&1); got=$?
  [[ $got == "$rc" ]] || fail "$(basename "$dir"): exit status $got, expected $rc; output: $out"
  for p in "$@"; do
    grep -qF -- "$p" <<<"$out" || fail "$(basename "$dir"): output lacks '$p'; output: $out"
  done
}

make_repo "$tmp/clean"
printf '# Format\n\nTables carry mapping version 3 and schema version 1.\nTables of the earlier mapping version 2 are rejected.\n' \
  >"$tmp/clean/docs/format.md"
printf '<!-- skylut bench begin -->\nray-march 16 x 8 (the seed)\n<!-- skylut bench end -->\n' >"$tmp/clean/docs/bench.md"
expect "$tmp/clean" 0 "files OK (schema version 1, mapping version 3, manifest version 1)"

make_repo "$tmp/stale"
printf '# Format\n\nThe table uses\nmapping version 2 for its sun axis.\n| table schema | 2 |\n' >"$tmp/stale/docs/format.md"
printf 'Intro.\nAs the seed eq. 5 shows (field notes §3), the issue was time-boxed.\n' >"$tmp/stale/README.md"
expect "$tmp/stale" 1 \
  "docs/format.md:4: mapping version 2 quoted ('mapping version 2'), but the code's is 3" \
  "docs/format.md:5: schema version 2 quoted" "(newer than the code)" \
  "README.md:2: forbidden reference 'seed eq.'" "README.md:2: forbidden reference 'field notes'" \
  "README.md:2: forbidden reference '§'" "README.md:2: forbidden reference 'issue'" \
  "README.md:2: forbidden reference 'time-boxed'"

make_repo "$tmp/unterminated"
printf '<!-- skylut bench begin -->\ntext\n' >"$tmp/unterminated/docs/bench.md"
expect "$tmp/unterminated" 1 "docs/bench.md:2: a '<!-- skylut bench ... begin -->' marker has no matching end marker"

make_repo "$tmp/layout"
mkdir -p "$tmp/layout/tools/x" "$tmp/layout/tools/y"
printf '# Docs\n\n## Layout\n\n| folder | holds |\n|---|---|\n| `docs/` | d |\n| `lib/` | l |\n| `tools/x/` | x |\n| `gone/` | g |\n' \
  >"$tmp/layout/docs/README.md"
expect "$tmp/layout" 1 "docs/README.md:3: the layout table does not list the folder 'tools/y/'" \
  "docs/README.md:3: the layout table lists 'gone/', which is not in the tree"

mkdir -p "$tmp/noheaders/docs" && echo "text" >"$tmp/noheaders/docs/a.md"
expect "$tmp/noheaders" 2 "cannot find kSchemaVersion"

(( failures == 0 )) && echo "docs_check_selftest: all cases behave as expected"
exit $(( failures > 0 ))

#!/usr/bin/env bash
# Docs that match the code: every repository path a page names (README.md and docs/*.md; a source,
# header, script, suite or page under lib/, tools/, tests/, bench/, examples/, cmake/, docs/ or
# suites/) must exist, so that moving or renaming a file cannot leave a page pointing at nothing.
# Patterns (`lib/src/**.cpp`, `report_*.cpp`, `{a,b}.hpp`) are not paths and are not matched.
# Usage: doc_paths_exist.sh SOURCE_DIR
set -euo pipefail
cd "${1:?usage: $0 SOURCE_DIR}"
status=0
while IFS=: read -r page line path; do
  if [[ ! -e "$path" ]]; then
    echo "$page:$line: names $path, which does not exist"
    status=1
  fi
done < <(grep -oHnP '(?<![A-Za-z0-9_./-])(lib|tools|tests|bench|examples|cmake|docs|suites)/[A-Za-z0-9_./-]*[A-Za-z0-9_]\.(hpp|cpp|md|toml|sh|py|cmake|in)\b' \
  README.md docs/*.md || true)
[[ $status -eq 0 ]] && echo "every path README.md and docs/*.md name exists"
exit "$status"

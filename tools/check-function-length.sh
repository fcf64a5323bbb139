#!/usr/bin/env bash
# Fails when a function in lib/ or tools/ is longer than 60 lines (signature to closing brace), except
# those named in tools/function-length-allowlist.txt. The scan itself is check-function-length.py.
# Usage: check-function-length.sh SOURCE_DIR [--max N]
set -euo pipefail
source_dir="${1:?usage: $0 SOURCE_DIR [--max N]}"
shift
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
exec python3 "$here/check-function-length.py" "$source_dir" --allowlist "$here/function-length-allowlist.txt" "$@"

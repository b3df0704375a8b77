#!/usr/bin/env bash
# Regenerates the golden diagnostics tests/diag/<kind>/<name>.stderr from lcrun's actual output, on
# purpose: review the printed diffs (and `git diff tests/diag`) before committing.
#
#   scripts/update_diag_goldens.sh [--lcrun PATH] [CASE.lc ...]
#
# Without cases, every tests/diag/*/*.lc. PATH defaults to $LCRUN, then build/dev/src/lcrun,
# then build/release/src/lcrun. Cases whose exit status differs from their `# expect-exit:`
# line are reported and left alone (the script then exits 1).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

lcrun="${LCRUN:-}"
if [[ "${1:-}" == "--lcrun" ]]; then
  lcrun="$2"
  shift 2
fi
if [[ -z "$lcrun" ]]; then
  for candidate in build/dev/src/lcrun build/release/src/lcrun; do
    if [[ -x "$candidate" ]]; then lcrun="$candidate"; break; fi
  done
fi
if [[ -z "$lcrun" || ! -x "$lcrun" ]]; then
  echo "error: no lcrun executable found; build it or pass --lcrun PATH" >&2
  exit 2
fi

if [[ $# -eq 0 ]]; then
  shopt -s nullglob
  set -- tests/diag/*/*.lc
  if [[ $# -eq 0 ]]; then
    echo "no cases in tests/diag" >&2
    exit 0
  fi
fi

status=0
python3 tests/run_diag.py --lcrun "$lcrun" --update "$@" || status=$?
echo
echo "git diff --stat tests/diag:"
git diff --stat -- tests/diag || true
untracked="$(git ls-files --others --exclude-standard -- tests/diag)"
if [[ -n "$untracked" ]]; then
  echo "untracked (new) files:"
  echo "$untracked" | sed 's/^/  /'
fi
exit "$status"

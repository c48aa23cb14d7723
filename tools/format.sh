#!/usr/bin/env bash
# Format the C++ sources with .clang-format, or check them.
#   bash tools/format.sh            rewrite every file that is not formatted
#   bash tools/format.sh --check    change nothing; list the files that are not formatted and
#                                   exit 1 if there are any
#   bash tools/format.sh [--check] FILE...   only these files
# The style is pinned to clang-format 14 (Debian 12's): other versions format some constructs
# differently, so they are refused unless ROCKDEM_ANY_CLANG_FORMAT=1.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi

cf=""
for c in clang-format-14 clang-format; do
  if command -v "$c" > /dev/null; then cf=$c; break; fi
done
if [ -z "$cf" ]; then
  echo "format.sh: clang-format not found (apt-get install clang-format)" >&2
  exit 2
fi
major=$("$cf" --version | sed -n 's/.*version \([0-9]*\).*/\1/p')
if [ "$major" != 14 ] && [ "${ROCKDEM_ANY_CLANG_FORMAT:-0}" != 1 ]; then
  echo "format.sh: $cf is version $major; the style is checked with 14 (set ROCKDEM_ANY_CLANG_FORMAT=1 to use it anyway)" >&2
  exit 2
fi

if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(find core parallel io scenarios tests -type f \( -name '*.cpp' -o -name '*.hpp' \) | sort)
fi

if [ $check -eq 0 ]; then
  "$cf" -i --style=file "${files[@]}"
  exit 0
fi
# One clang-format run over all files: it reports each unformatted spot as an error.
if out=$("$cf" --style=file --dry-run --Werror "${files[@]}" 2>&1); then exit 0; fi
bad=$(printf '%s\n' "$out" | sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
if [ -z "$bad" ]; then printf '%s\n' "$out" >&2; exit 2; fi
printf 'not formatted: %s\n' $bad
echo "format.sh: run 'bash tools/format.sh' to format them" >&2
exit 1

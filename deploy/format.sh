#!/usr/bin/env bash
# Formats the project's C++ sources with clang-format and the checkout's .clang-format.
#   deploy/format.sh           rewrites every file that does not follow the style
#   deploy/format.sh --check   changes nothing; lists each file that does not follow it and
#                              exits 1 if there is one (the test format_check runs this)
# The files: the C++ sources git tracks or would (not ignored), or, outside a git checkout, every .h/.cc under the
# project's folders.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
check=false
[[ ${1:-} == --check ]] && check=true
formatter=$(command -v clang-format || true)
if [[ -z $formatter ]]; then
  echo "format: clang-format is not installed (deploy/setup.sh installs it)" >&2
  exit 2
fi
cd "$here"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.h' '*.cc')
else
  mapfile -t files < <(find benchmarks common deploy idl robot server sim tests -name '*.h' -o -name '*.cc' | sort)
fi
if ! $check; then
  "$formatter" -i --style=file "${files[@]}"
  exit 0
fi
unformatted=0
for f in "${files[@]}"; do
  if ! "$formatter" --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "format: $f does not follow .clang-format (deploy/format.sh rewrites it)"
    unformatted=$((unformatted + 1))
  fi
done
if ((unformatted)); then
  echo "format: $unformatted of ${#files[@]} files need formatting"
  exit 1
fi
echo "format: all ${#files[@]} files follow .clang-format"

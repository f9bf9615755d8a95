#!/usr/bin/env bash
# The format check: every C++ source and header of the project is as clang-format (.clang-format)
# writes it. Prints the files that are not, and how to fix them.
#   check_format.sh SOURCE_DIR [CLANG_FORMAT]
set -euo pipefail
src="$1"
cf="${2:-clang-format}"
cd "$src"
mapfile -t files < <(find idl runtime components tools tests -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -not -path 'tests/data/*' | sort)
bad=()
for f in "${files[@]}"; do
  if ! "$cf" --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done
if [ ${#bad[@]} -gt 0 ]; then
  printf '%s: not formatted\n' "${bad[@]}"
  echo "${#bad[@]} of ${#files[@]} files differ from .clang-format; fix with: $cf -i --style=file FILE..."
  exit 1
fi
echo "${#files[@]} files formatted as .clang-format says"

#!/usr/bin/env bash
# Fails (listing the files) when a C++ source or header under src/, tests/ or bench/ differs from
# what clang-format makes of it with the repository's .clang-format (docs/reference/building.md, "Code style").
# Fix with: clang-format -i FILE...
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format >/dev/null || { echo "check_format: clang-format not installed (scripts/deps.sh installs it)" >&2; exit 1; }
mapfile -t files < <(find src tests bench python examples -name '*.cc' -o -name '*.h' | sort)
# One clang-format run over all files; its complaints name file:line:col.
if ! report=$(clang-format --dry-run --Werror "${files[@]}" 2>&1); then
  mapfile -t bad < <(grep -o '^[^:]*\.\(cc\|h\):' <<<"$report" | sort -u | tr -d ':')
  echo "check_format: ${#bad[@]} of ${#files[@]} files are not clang-formatted: ${bad[*]}" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files clang-formatted"

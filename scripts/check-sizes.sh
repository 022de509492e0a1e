#!/usr/bin/env bash
# The size rules of docs/architecture.md: no source file over 600 lines (tests included) and no
# function over 120 lines outside tests. Function extents come from Universal Ctags
# (--fields=+ne); exits 77 (skipped) without it, 1 listing every offender, 0 when all keep.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
max_file="${MAX_FILE_LINES:-600}"
max_function="${MAX_FUNCTION_LINES:-120}"
cd "$root"
if ! ctags --version 2>/dev/null | grep -q 'Universal Ctags'; then
    echo "skipped: Universal Ctags is not installed (Debian: universal-ctags)"
    exit 77
fi
# The project's sources: tracked files in a git checkout, else every file under the folders.
sources() {  # FOLDER...
    if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
        git ls-files "${@/%//*}" | grep -E '\.(cpp|h)$'
    else
        find "$@" -name '*.cpp' -o -name '*.h'
    fi
}
status=0
while read -r n f; do
    [ "$f" = total ] && continue
    if [ "$n" -gt "$max_file" ]; then echo "file over $max_file lines: $f ($n)"; status=1; fi
done < <(sources engine renderer ui apps bench fuzz tests | xargs wc -l)
while IFS=$'\t' read -r n where; do
    echo "function over $max_function lines: $where ($n)"; status=1
done < <(sources engine renderer ui apps bench fuzz |
         ctags -L - --languages=C++ --kinds-C++=f --fields=+ne --output-format=json -f - 2>/dev/null |
         python3 -c "
import json, sys
for line in sys.stdin:
    t = json.loads(line)
    if 'end' in t and t['end'] - t['line'] + 1 > $max_function:
        print(f\"{t['end'] - t['line'] + 1}\t{t['path']}:{t['line']} {t.get('scope', '') + '::' if t.get('scope') else ''}{t['name']}\")
")
[ $status -eq 0 ] && echo "sizes: no file over $max_file lines, no function over $max_function lines outside tests"
exit $status

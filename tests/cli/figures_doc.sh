#!/bin/sh
# docs/figures.md lists exactly the figures of the library's catalogue: the block between its
# figures:begin and figures:end markers equals `floqtrack figures`.
# Usage: figures_doc.sh FLOQTRACK SOURCE_DIR
set -eu
doc="$2/docs/figures.md"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed -n '/<!-- figures:begin -->/,/<!-- figures:end -->/p' "$doc" | sed '1d;$d' >"$tmp/doc"
"$1" figures >"$tmp/cat"
if ! cmp -s "$tmp/doc" "$tmp/cat"; then
    echo "FAIL docs/figures.md differs from 'floqtrack figures' (< doc, > catalogue):"
    diff "$tmp/doc" "$tmp/cat" || true
    exit 1
fi
echo "ok   docs/figures.md lists the $(($(wc -l <"$tmp/cat") - 2)) catalogue entries"

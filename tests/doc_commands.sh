#!/usr/bin/env bash
# Runs every command block of the markdown files given that is marked runnable: a line
# "<!-- runnable -->" just before a ```sh fence. Each block runs with bash -euo pipefail in
# a fresh temporary folder that holds worlds/ and examples/ (links to the repository's),
# with `formation` on PATH meaning the build's. Fails, naming FILE:LINE, on the first
# block that fails; fails too when the files hold no runnable block at all.
# Usage: doc_commands.sh SOURCE_DIR FORMATION_BINARY FILE.md...
set -uo pipefail
src=$1 bin=$2
shift 2
bindir=$(mktemp -d)
trap 'rm -rf "$bindir"' EXIT
ln -s "$bin" "$bindir/formation"
blocks=0
for md in "$@"; do
  # Each runnable block as "LINE<TAB>command lines joined by \x1f".
  while IFS=$'\t' read -r line body; do
    [ -n "$line" ] || continue
    blocks=$((blocks + 1))
    work=$(mktemp -d)
    ln -s "$src/worlds" "$work/worlds"
    ln -s "$src/examples" "$work/examples"
    script=$(printf '%s' "$body" | tr '\037' '\n')
    if ! (cd "$work" && PATH="$bindir:$PATH" bash -euo pipefail -c "$script") > "$work.log" 2>&1; then
      echo "$md:$line: error: a runnable block failed:" >&2
      printf '%s\n' "$script" | sed 's/^/  $ /' >&2
      echo "--- output ---" >&2
      tail -n 30 "$work.log" >&2
      rm -rf "$work" "$work.log"
      exit 1
    fi
    echo "ok $md:$line ($(printf '%s\n' "$script" | grep -c .) commands)"
    rm -rf "$work" "$work.log"
  done < <(awk '
    prev == "<!-- runnable -->" && $0 == "```sh" { inb = 1; start = NR; body = ""; prev = $0; next }
    inb && /^```/ { print start "\t" body; inb = 0; prev = $0; next }
    inb { body = body (body == "" ? "" : "\037") $0 }
    { prev = $0 }' "$md")
done
if [ "$blocks" -eq 0 ]; then
  echo "error: no runnable block in $*" >&2
  exit 1
fi

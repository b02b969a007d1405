#!/usr/bin/env bash
# Compares `formation SUB --help` of every subcommand with docs/cli.md, both ways: the
# subcommands `formation --help` lists and the page's "## `formation SUB`" sections, and
# in each, the long options the help lists and those the section's table names.
# Usage: cli_docs.sh FORMATION_BINARY CLI.md
set -uo pipefail
bin=$1 page=$2
fail=0
report() { echo "$page: error: $*" >&2; fail=1; }

subs_help=$("$bin" --help | sed -n '/^Subcommands:/,/^$/p' | awk 'NR > 1 && NF {print $1}' | sort -u)
subs_page=$(grep -oE '^## `formation [a-z]+`$' "$page" | sed -E 's/^## `formation ([a-z]+)`$/\1/' | sort -u)
[ -n "$subs_help" ] || report "formation --help lists no subcommand"
while read -r s; do [ -n "$s" ] && report "formation --help lists '$s', which has no section"; done < <(comm -23 <(echo "$subs_help") <(echo "$subs_page"))
while read -r s; do [ -n "$s" ] && report "the page has a section for '$s', which formation --help does not list"; done < <(comm -13 <(echo "$subs_help") <(echo "$subs_page"))

for sub in $subs_help; do
  help_opts=$("$bin" "$sub" --help | sed -n '/^Options:/,/^$/p' | grep -oE '^ +(-[A-Za-z],)?--[a-z0-9-]+' |
              grep -oE -- '--[a-z0-9-]+' | grep -vx -- '--help' | sort -u)
  page_opts=$(awk -v h="## \`formation $sub\`" '$0 == h {f = 1; next} f && /^## / {exit} f' "$page" |
              grep -E '^\| `-' | cut -d'|' -f2 | grep -oE -- '--[a-z0-9-]+' | sort -u)
  [ -n "$help_opts" ] || report "formation $sub --help lists no option"
  while read -r o; do [ -n "$o" ] && report "$o is in formation $sub --help but not in the page's table for $sub"; done < <(comm -23 <(echo "$help_opts") <(echo "$page_opts"))
  while read -r o; do [ -n "$o" ] && report "$o is in the page's table for $sub but not in formation $sub --help"; done < <(comm -13 <(echo "$help_opts") <(echo "$page_opts"))
done
[ "$fail" -eq 0 ] && echo "PASS: $(echo "$subs_help" | wc -w) subcommands, their options as the help lists them"
exit "$fail"

#!/bin/sh
# formation view's embedded data is JSON inside a <script> element: a name holding
# "</script>" would end that element early and "<!--<script" would swallow the viewer's
# own script. A world, a robot and an obstacle named so, run to a page: the page has
# exactly its own two script elements (two openings, two closings), no "<!--" anywhere,
# and the names in the data escaped (\u003c ... \u003e). No browser needed. The control is
# the attack itself: an unescaped name adds a closing tag (tests/mutants/ M8 shows this
# test failing when script_safe stops escaping).
# Usage: view_hostile_names.sh FORMATION WORK_DIR
set -u
formation=$1 work=$2
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
cat > "$work/w.yaml" <<'YAML'
name: "a</script><script>alert(1)</script>"
time: {dt: 0.05, duration: 0.5}
goal: {position: [3, 0]}
robots:
  - {name: "</SCRIPT><img src=x>", position: [0, 0], leader: true}
  - {name: "<!--<script>", position: [-2, 0]}
obstacles:
  - {name: "&<\u2028>", position: [1.5, 2], radius: 0.3}
YAML
"$formation" run "$work/w.yaml" --view "$work/page.html" --quiet || fail "the run failed"
page=$work/page.html
[ -s "$page" ] || fail "no page"
opens=$(grep -oi '<script' "$page" | wc -l)
closes=$(grep -oi '</script' "$page" | wc -l)
[ "$opens" -eq 2 ] || fail "$opens script openings, not the page's own 2"
[ "$closes" -eq 2 ] || fail "$closes closing script tags, not the page's own 2"
! grep -q '<!--' "$page" || fail "'<!--' stands in the page"
grep -qF 'a\u003c/script\u003e\u003cscript\u003ealert(1)\u003c/script\u003e' "$page" || fail "the world's name is not escaped"
grep -qF '\u003c!--\u003cscript\u003e' "$page" || fail "the robot's name is not escaped"
grep -qF '\u0026\u003c\u2028\u003e' "$page" || fail "the obstacle's name is not escaped"
echo "PASS: hostile names stay inside the page's data"

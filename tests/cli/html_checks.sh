#!/usr/bin/env bash
# The fit's HTML page (report.html) end to end: `gaitid fit` writes it, `gaitid report FIT --html` rebuilds the
# same bytes from fit.yaml; it asks for nothing over the network; headless Chromium opens it, its DOM has every
# section, and a screenshot is saved (to $GAITID_HTML_SHOTS when set). Without Chromium the browser checks
# are skipped (exit 77) after the file checks have run.
#   html_checks.sh GAITID SRC [CHROMIUM]
set -u
G="$1"; SRC="$2"; CHROME="${3:-$(command -v chromium || command -v chromium-browser || true)}"
W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fail=0; pass=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
cp "$SRC/configs/orthosis.yaml" "$W/o.yaml"
sed -i "s#../datasets/synthetic_orthosis.csv#$W/trial.csv#" "$W/o.yaml"
"$G" simulate "$W/o.yaml" --out "$W/trial.csv" --seed 3 >/dev/null 2>&1 || bad simulate
"$G" fit "$W/o.yaml" --out "$W/fit" --quiet --threads 2 >/dev/null 2>&1 || bad fit
P="$W/fit/report.html"
[ -s "$P" ] && ok || bad "no report.html"
# Rebuilt from fit.yaml alone: the same page.
"$G" report "$W/fit/fit.yaml" --html --out "$W/rebuilt.html" >/dev/null 2>&1 || bad "report --html"
cmp -s "$P" "$W/rebuilt.html" && ok || bad "report --html differs from the fit's page"
"$G" report "$W/fit/fit.yaml" --html --time-axis percent --out "$W/percent.html" >/dev/null 2>&1 && grep -q "stance from heel strike to toe off (%)" "$W/percent.html" \
  && ok || bad "--time-axis percent"
out=$("$G" report "$W/fit/fit.yaml" --html --time-axis cycle --out "$W/x.html" 2>&1); rc=$?
[ $rc -ne 0 ] && [ ! -e "$W/x.html" ] && ok || bad "--time-axis cycle accepted: $out"
# Self-contained: no script, no external resource (the SVG namespace is an identifier, not a request).
grep -Eio '(src|href)="[^"#][^"]*"' "$P" | grep -Eiv '^(src|href)="#' > "$W/refs"; [ ! -s "$W/refs" ] && ok || bad "external references: $(head -3 "$W/refs")"
grep -Eiq '<script|<link |<img |<iframe|@import|url\(' "$P" && bad "script, link, image or import in the page" || ok
grep -Eo 'https?://[^" ]*' "$P" | sort -u | grep -v '^http://www.w3.org/2000/svg$' > "$W/urls"; [ ! -s "$W/urls" ] && ok || bad "URLs: $(cat "$W/urls")"
# --fixed-from: an earlier fit evaluated on the trial, which the page shows as held out (blue).
"$G" fit "$W/o.yaml" --fixed-from "$W/fit/fit.yaml" --out "$W/held" --quiet >/dev/null 2>&1 && grep -q 'id="heldout-0"' "$W/held/report.html" \
  && grep -q "#1f77b4" "$W/held/report.html" && ok || bad "--fixed-from page has no held-out trial"
size=$(stat -c %s "$P"); [ "$size" -lt 1000000 ] && ok || bad "page is $size bytes"
for id in summary trials parameters correlations trial-0 energy settings; do grep -q "id=\"$id\"" "$P" && ok || bad "no section $id"; done
grep -q "SYNTHETIC" "$P" && ok || bad "synthetic trial not marked"
if [ -z "$CHROME" ] || [ ! -x "$CHROME" ]; then echo "$pass passed, $fail failed; chromium absent: browser checks skipped"; [ $fail -eq 0 ] && exit 77 || exit 1; fi
# Headless Chromium, every host unresolvable: the page must render from the file alone.
C=("$CHROME" --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run --user-data-dir="$W/profile"
   --host-resolver-rules="MAP * ~NOTFOUND" --virtual-time-budget=2000)
timeout 60 "${C[@]}" --dump-dom "file://$P" > "$W/dom.html" 2>/dev/null || bad "chromium --dump-dom"
for id in summary trials parameters correlations trial-0 energy settings; do grep -q "id=\"$id\"" "$W/dom.html" && ok || bad "DOM lacks section $id"; done
n=$(grep -o "<svg" "$W/dom.html" | wc -l); [ "$n" -ge 8 ] && ok || bad "DOM has $n SVG figures"
for h in "Stance ankle angle" "Ground reaction force of the stance foot" "Contact of each sphere over stance" "Ankle moment against ankle angle" \
         "Ankle power over stance" "Ankle work over stance"; do grep -q "$h" "$W/dom.html" && ok || bad "DOM lacks the figure '$h'"; done
shots="${GAITID_HTML_SHOTS:-$W}"; mkdir -p "$shots"
timeout 60 "${C[@]}" --window-size=1280,5200 --screenshot="$shots/orthosis_report.png" "file://$P" >/dev/null 2>&1
[ -s "$shots/orthosis_report.png" ] && ok || bad "no screenshot"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

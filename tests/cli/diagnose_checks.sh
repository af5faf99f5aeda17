#!/usr/bin/env bash
# gaitid diagnose end to end: a moment delay hidden in a trial by `gaitid simulate --set
# model.moment_delay=...` is named by `gaitid diagnose` from the plain trial file, with its interval covering
# the truth; diagnosis.yaml has the documented keys; bad input gives a named error and no output.
set -u
G="$1"; SRC="$2"; W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fail=0; pass=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
cp "$SRC/configs/diagnose_orthosis.yaml" "$W/d.yaml"
sed -i "s#../datasets/synthetic_orthosis.csv#$W/trial.csv#" "$W/d.yaml"
"$G" simulate "$W/d.yaml" --out "$W/trial.csv" --seed 4 --set model.moment_delay=0.025 >/dev/null 2>&1 || bad simulate
grep -q "SYNTHETIC" "$W/trial.csv" && ok || bad "trial not labelled synthetic"
# Two candidates keep this check short; the full catalogue runs in test_diagnose.
# Two rounds: the second includes what the first named and diagnoses again (DIR/extended.yaml).
"$G" diagnose "$W/d.yaml" --out "$W/diag" --quiet --threads 2 --set 'diagnose.candidates=[moment_delay, afo_damping]' \
  --set diagnose.rounds=2 >/dev/null 2>&1 || bad "diagnose rc"
Y="$W/diag/diagnosis.yaml"
for k in "cause:" "rmse_before_deg:" "rmse_after_deg:" "delta_bic:" "candidates:" "delay_ms:" "metatarsal_check:"; do grep -q "$k" "$Y" && ok || bad "diagnosis.yaml lacks $k"; done
cause=$(awk '/^verdict:/{f=1} f&&/cause:/{print $2; exit}' "$Y")
[ "$cause" = moment_delay ] && ok || bad "verdict '$cause', hidden: moment_delay"
ci=$(awk '/delay_ms:/{f=1} f&&/ci95:/{gsub(/[\[\],]/," "); print $2, $3; exit}' "$Y")
awk -v lo="${ci% *}" -v hi="${ci#* }" 'BEGIN{exit !(lo<=25 && 25<=hi)}' && ok || bad "interval [$ci] misses 25 ms"
for f in diagnosis.txt diagnosis.html residual.svg profile_moment_delay.svg extended.yaml; do [ -s "$W/diag/$f" ] && ok || bad "missing $f"; done
# diagnosis.html: self-contained (no external reference), every section; in headless Chromium where installed.
P="$W/diag/diagnosis.html"
grep -Eio '(src|href)="[^"#][^"]*"' "$P" | grep -q . && bad "diagnosis.html has external references" || ok
grep -Eo 'https?://[^" ]*' "$P" | grep -qv '^http://www.w3.org/2000/svg$' && bad "diagnosis.html has URLs" || ok
grep -q "Cause: moment_delay" "$P" && grep -q "Profile of moment_delay" "$P" && grep -q "Profile of afo_damping" "$P" && ok || bad "diagnosis.html: verdict or profiles"
CHROME=$(command -v chromium || true)
if [ -n "$CHROME" ]; then
  timeout 60 "$CHROME" --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir="$W/profile" --host-resolver-rules="MAP * ~NOTFOUND" \
    --dump-dom "file://$P" > "$W/dom.html" 2>/dev/null
  for id in verdict residual metatarsal candidates cand-moment_delay trials parameters correlations trial-0; do grep -q "id=\"$id\"" "$W/dom.html" && ok || bad "DOM lacks $id"; done
fi
# extended.yaml runs as it is, from another folder, and fits the named extension near its truth (25 ms).
grep -q "^  included: \[moment_delay\]" "$Y" && ok || bad "chain.included: $(grep -A1 '^chain:' "$Y")"
(cd / && "$G" fit "$W/diag/extended.yaml" --out "$W/ext" --quiet >/dev/null 2>&1) || bad "gaitid fit extended.yaml"
md=$(awk '/^  moment_delay:/{f=1} f&&/value:/{print $2; exit}' "$W/ext/fit.yaml" 2>/dev/null)
awk -v m="${md:-nan}" 'BEGIN{exit !(m>0.019 && m<0.031)}' && ok || bad "extended fit: moment_delay '$md' s, truth 0.025"
# metatarsal_driven.yaml (the trial carries its toe angle): the check's driven refit as a config; gaitid fit
# from another folder starts where the check ended (its ankle RMSE) and ends no worse.
(cd / && "$G" fit "$W/diag/metatarsal_driven.yaml" --out "$W/mtd" --quiet >/dev/null 2>&1) || bad "gaitid fit metatarsal_driven.yaml"
awk '/^model:/{m=1} m&&/^  free:/{f=1; next} f&&/^    - /{print $2; next} f{exit}' "$W/diag/metatarsal_driven.yaml" > "$W/free.txt"
[ -s "$W/free.txt" ] && ! grep -q "mtp_r" "$W/free.txt" && ok || bad "metatarsal_driven.yaml: model.free [$(tr "\n" " " < "$W/free.txt")] must list coordinates and not mtp_r"
dr=$(awk '/^metatarsal_check:/{f=1} f&&/ankle_rmse_deg:/{gsub(/[\[\],]/," "); print $3; exit}' "$Y")
r0=$(awk '/^rmse_initial_deg:/{print $2; exit}' "$W/mtd/fit.yaml" 2>/dev/null)
r1=$(awk '/^rmse_deg:/{print $2; exit}' "$W/mtd/fit.yaml" 2>/dev/null)
awk -v d="${dr:-nan}" -v a="${r0:-nan}" -v b="${r1:-nan}" 'BEGIN{exit !(d>0 && (a-d)^2 < (1e-6*d)^2 && b <= a + 1e-9)}' && ok \
  || bad "metatarsal_driven fit: initial $r0, final $r1 deg against the check's $dr"
# Diagnosed again into the same folder with the stance toes driven (no check): the earlier run's
# metatarsal_driven.yaml does not stay beside the new diagnosis.
"$G" diagnose "$W/d.yaml" --out "$W/diag" --quiet --threads 2 --set 'diagnose.candidates=[moment_delay]' --set 'model.free=[ankle_*]' \
  >/dev/null 2>&1 || bad "diagnose with model.free=[ankle_*]"
grep -q "not applicable: the stance metatarsal joint" "$W/diag/diagnosis.yaml" && ok || bad "metatarsal_check note: $(grep -A2 '^metatarsal_check' "$W/diag/diagnosis.yaml")"
[ ! -e "$W/diag/metatarsal_driven.yaml" ] && ok || bad "an earlier run's metatarsal_driven.yaml stayed"
# The truth's toes driven by gaitid's pattern (model.free without mtp_r when simulating), fitted with the
# spring: the catalogue's metatarsal damper is a stand-in the check sees, so the chain's second round drives
# the joint by its measured angle (not the damper), and extended.yaml is that model; gaitid fit runs it.
"$G" simulate "$W/d.yaml" --out "$W/toes.csv" --set 'model.free=[ankle_*]' >/dev/null 2>&1 || bad "simulate toes driven"
"$G" diagnose "$W/d.yaml" --out "$W/toes" --quiet --threads 2 --set trial.file="$W/toes.csv" --set 'diagnose.candidates=[metatarsal_damping]' \
  --set diagnose.rounds=2 >/dev/null 2>&1 || bad "diagnose the toes-driven trial"
grep -q "^  included: \[metatarsal_driven\]" "$W/toes/diagnosis.yaml" && ok || bad "toes: chain.included: $(grep -A1 '^chain:' "$W/toes/diagnosis.yaml")"
awk '/^model:/{m=1} m&&/^  free:/{f=1; next} f&&/^    - /{print $2; next} f{exit}' "$W/toes/extended.yaml" > "$W/free2.txt"
[ -s "$W/free2.txt" ] && ! grep -q "mtp_r" "$W/free2.txt" && ! grep -q "metatarsal.c" "$W/toes/extended.yaml" && ok \
  || bad "toes: extended.yaml model.free [$(tr "\n" " " < "$W/free2.txt")], or the damper included"
(cd / && "$G" fit "$W/toes/extended.yaml" --out "$W/toesfit" --quiet >/dev/null 2>&1) || bad "gaitid fit toes extended.yaml"
tr1=$(awk '/^rmse_deg:/{print $2; exit}' "$W/toesfit/fit.yaml" 2>/dev/null)
awk -v r="${tr1:-nan}" 'BEGIN{exit !(r>0.2 && r<0.36)}' && ok || bad "toes extended fit: ankle RMSE '$tr1' deg, noise 0.3"
# diagnose.metatarsal_check: off runs no check: the same trial's damper stands, nothing said of the toes.
"$G" diagnose "$W/d.yaml" --out "$W/toes" --quiet --threads 2 --set trial.file="$W/toes.csv" --set 'diagnose.candidates=[metatarsal_damping]' \
  --set diagnose.metatarsal_check=off >/dev/null 2>&1 || bad "diagnose metatarsal_check=off"
grep -q "not run (diagnose.metatarsal_check: off)" "$W/toes/diagnosis.yaml" && ! grep -q "stand-in" "$W/toes/diagnosis.yaml" \
  && [ ! -e "$W/toes/metatarsal_driven.yaml" ] && ok || bad "metatarsal_check off: $(grep -A2 '^metatarsal_check' "$W/toes/diagnosis.yaml")"
out=$("$G" diagnose "$W/d.yaml" --out "$W/bad" --set diagnose.metatarsal_check=on 2>&1); rc=$?
[ $rc -ne 0 ] && grep -q "diagnose.metatarsal_check.*expected auto or off, found 'on'" <<<"$out" && ok || bad "bad metatarsal_check: $out"
out=$("$G" diagnose "$W/d.yaml" --out "$W/bad" --set 'diagnose.candidates=[moment_dealy]' 2>&1); rc=$?
[ $rc -ne 0 ] && grep -q "did you mean 'moment_delay'" <<<"$out" && ok || bad "unknown candidate: $out"
# The deprecated spelling (extensions.<entry>.<key>, display units) still works for this release and says
# what to write instead; it gives the same trial as model.moment_delay.
out=$("$G" simulate "$W/d.yaml" --out "$W/trial_old.csv" --seed 4 --set extensions.moment_delay.delay_ms=25 2>&1) \
  && grep -q "extensions.moment_delay.delay_ms is deprecated.*write model.moment_delay: 0.025 (s)" <<<"$out" \
  && cmp -s <(grep -v generated_by "$W/trial.csv") <(grep -v generated_by "$W/trial_old.csv") && ok || bad "deprecated extensions spelling: $out"
out=$("$G" simulate "$W/d.yaml" --out "$W/t2.csv" --set model.moment_delay=0.02 --set extensions.moment_delay.delay_ms=20 2>&1); rc=$?
[ $rc -ne 0 ] && grep -q "keep model.moment_delay" <<<"$out" && ok || bad "both spellings at once: $out"
out=$("$G" simulate "$W/d.yaml" --out "$W/t2.csv" --set extensions.afo_dampin.c=1 2>&1); rc=$?
[ $rc -ne 0 ] && grep -q "afo_damping" <<<"$out" && ok || bad "unknown extension: $out"
out=$("$G" diagnose "$W/d.yaml" --out "$W/bad" --set diagnose.threshold=bayes 2>&1); rc=$?
[ $rc -ne 0 ] && grep -q "diagnose.threshold.*expected bic or bootstrap" <<<"$out" && ok || bad "bad threshold rule: $out"
out=$("$G" diagnose "$W/d.yaml" --out "$W/bad" --set diagnose.threshold=bootstrap --set diagnose.bootstrap.trials=5 2>&1); rc=$?
[ $rc -ne 0 ] && grep -q "diagnose.bootstrap.trials.*at least 20" <<<"$out" && ok || bad "too few bootstrap trials: $out"
[ ! -e "$W/bad/diagnosis.yaml" ] && [ ! -e "$W/t2.csv" ] && ok || bad "a failed run left output"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

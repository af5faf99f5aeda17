#!/usr/bin/env bash
# End-to-end checks of the gaitid command line: bad input gives a named error and a non-zero exit
# with no output left behind; simulate -> fit -> report recovers the truth of a synthetic trial.
set -u
G="$1"; SRC="$2"; W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fail=0; pass=0
expect_error() {  # name, pattern, command...
  local name="$1" pat="$2"; shift 2
  local out; out=$("$@" 2>&1); local rc=$?
  if [ $rc -ne 0 ] && grep -q -- "$pat" <<<"$out"; then pass=$((pass+1)); else echo "FAIL $name (rc=$rc): $out"; fail=$((fail+1)); fi
}
cp "$SRC/configs/orthosis.yaml" "$W/o.yaml"
sed -i "s#../datasets/synthetic_orthosis.csv#$W/trial.csv#" "$W/o.yaml"
expect_error unknown_key "did you mean 'search.starts'" "$G" fit "$W/o.yaml" --set search.startz=3 --out "$W/x"
expect_error report_key "did you mean 'report.profile_max_free'" "$G" fit "$W/o.yaml" --set report.profile_max_fre=2 --out "$W/x"
expect_error report_negative "report.profile_max_free: expected a whole number in .0, 100000000., found -1" "$G" fit "$W/o.yaml" --set report.profile_max_free=-1 --out "$W/x"
expect_error lower_above_upper "above the upper bound" "$G" fit "$W/o.yaml" --set parameters.afo.k.lower=500 --out "$W/x"
expect_error initial_outside "outside its bounds" "$G" fit "$W/o.yaml" --set parameters.alpha.initial=3 --out "$W/x"
expect_error log_nonpositive "log scale needs a lower bound > 0" "$G" fit "$W/o.yaml" --set parameters.afo.k.lower=0 --out "$W/x"
expect_error missing_trial "does not exist" "$G" fit "$W/o.yaml" --out "$W/x"
expect_error missing_config "config file does not exist" "$G" fit "$W/nope.yaml"
expect_error unknown_param "did you mean 'afo.k'" "$G" fit "$W/o.yaml" --set parameters.afo.kk.initial=3
[ ! -e "$W/x/fit.yaml" ] && pass=$((pass+1)) || { echo "FAIL: a failed run left fit.yaml"; fail=$((fail+1)); }
# simulate, then fit the trial it wrote; the fit must come back near the truth (k 50, alpha 0.85).
"$G" simulate "$W/o.yaml" --out "$W/trial.csv" --seed 3 >/dev/null 2>&1 || { echo "FAIL simulate"; fail=$((fail+1)); }
mkdir -p "$W/ro" && chmod 500 "$W/ro"
if [ "$(id -u)" != 0 ]; then expect_error unwritable "not writable" "$G" fit "$W/o.yaml" --out "$W/ro/sub"; fi
expect_error unwritable_file "cannot be created" "$G" fit "$W/o.yaml" --out "$W/trial.csv/sub"
"$G" fit "$W/o.yaml" --out "$W/fit" --quiet >/dev/null 2>&1 || { echo "FAIL fit"; fail=$((fail+1)); }
k=$(awk '/^  afo.k:/{f=1} f&&/value:/{print $2; exit}' "$W/fit/fit.yaml")
a=$(awk '/^  alpha:/{f=1} f&&/value:/{print $2; exit}' "$W/fit/fit.yaml")
# The issue's criteria (k within 10 %, alpha within 0.03). Seed 3 gives k 48.7, alpha 0.873 (with the heel-strike
# nuisance offsets of configs/orthosis.yaml; 0.870 without); over 20
# noise seeds of this case alpha scatters with SD 0.024 and k with SD 2.0 (gaitid_coverage --seeds 20 --local lm --nuisance;
# the Cramer-Rao bound there: 0.025 and 2.1).
if awk -v k="$k" -v a="$a" 'BEGIN{exit !(k>45 && k<55 && a>0.82 && a<0.88)}'; then pass=$((pass+1)); else echo "FAIL recovery k=$k alpha=$a"; fail=$((fail+1)); fi
for f in fit.yaml report.txt ankle_angle.svg residual.svg moment_angle.svg; do [ -s "$W/fit/$f" ] && pass=$((pass+1)) || { echo "FAIL missing $f"; fail=$((fail+1)); }; done
"$G" report "$W/fit/fit.yaml" | grep -q "Termination:" && pass=$((pass+1)) || { echo "FAIL report"; fail=$((fail+1)); }
# Same config and seed: the same numbers.
"$G" fit "$W/o.yaml" --out "$W/fit2" --quiet --threads 1 >/dev/null 2>&1
grep -A1 "^  afo.k:" "$W/fit/fit.yaml" > "$W/a1"; grep -A1 "^  afo.k:" "$W/fit2/fit.yaml" > "$W/a2"
cmp -s "$W/a1" "$W/a2" && pass=$((pass+1)) || { echo "FAIL reproducibility"; fail=$((fail+1)); }
# --fixed-from: the earlier fit's parameters, all fixed, evaluated once on the same trial give its RMSE.
"$G" fit "$W/o.yaml" --fixed-from "$W/fit/fit.yaml" --out "$W/fixed" --quiet >/dev/null 2>&1 || { echo "FAIL fit --fixed-from"; fail=$((fail+1)); }
r1=$(awk '/^rmse_deg:/{print $2; exit}' "$W/fit/fit.yaml"); r2=$(awk '/^rmse_deg:/{print $2; exit}' "$W/fixed/fit.yaml")
e2=$(awk '/^evaluations:/{print $2; exit}' "$W/fixed/fit.yaml")
awk -v a="${r1:-1}" -v b="${r2:-2}" 'BEGIN{exit !(a-b < 1e-9 && b-a < 1e-9)}' && [ "${e2:-0}" = 1 ] && pass=$((pass+1)) \
  || { echo "FAIL --fixed-from: RMSE $r2 in $e2 evaluations, the fit's $r1"; fail=$((fail+1)); }
expect_error fixed_from_missing "cannot open the fit file" "$G" fit "$W/o.yaml" --fixed-from "$W/nope/fit.yaml" --out "$W/y"
# A parameter the config frees but the fit lacks would be fitted to the "held-out" trials: an error.
expect_error fixed_from_absent "absent from" "$G" fit "$W/o.yaml" --fixed-from "$W/fit/fit.yaml" --out "$W/y" \
  --set parameters.afo.c.initial=0.5 --set parameters.afo.c.lower=0 --set parameters.afo.c.upper=5
# A non-finite value in the fit file is named with that file, before any output is made.
awk '/^  alpha:/{f=1} f&&/^    value:/{sub(/value: .*/, "value: .nan"); f=0} {print}' "$W/fit/fit.yaml" > "$W/nan.yaml"
expect_error fixed_from_nan "nan.yaml: parameters.alpha.value: expected a finite number" "$G" fit "$W/o.yaml" --fixed-from "$W/nan.yaml" --out "$W/y"
[ ! -e "$W/y" ] && pass=$((pass+1)) || { echo "FAIL: a failed --fixed-from run left its output folder"; fail=$((fail+1)); }
# Per-trial parameters (name@j): an index past the trials, or a malformed one, names the config and the parameter.
expect_error trial_index_past "o.yaml: parameters.initial.ankle@3: trial index 3, but the fit has 1 trial" "$G" fit "$W/o.yaml" --out "$W/y" \
  --set parameters.initial.ankle@3.initial=0 --set parameters.initial.ankle@3.lower=-0.05 --set parameters.initial.ankle@3.upper=0.05
expect_error trial_index_bad "expected a trial index after '@'" "$G" fit "$W/o.yaml" --out "$W/y" --set parameters.initial.ankle@z.initial=0
[ ! -e "$W/y" ] && pass=$((pass+1)) || { echo "FAIL: a refused per-trial parameter left its output folder"; fail=$((fail+1)); }
"$G" --version | grep -q "gaitid " && pass=$((pass+1)) || { echo "FAIL --version"; fail=$((fail+1)); }
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

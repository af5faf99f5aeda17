#!/usr/bin/env bash
# Issue 18's catalogue of bad inputs: every one must stop gaitid with a non-zero exit code (or the
# signal's 128 + n) and a message that names the file, the key or column, what was expected and what
# was found, before the first simulation where it can; and leave the previous result set untouched.
# The expected texts come from the issue's specification (ranges of the physical values, budgets,
# seeds, threads), not from gaitid's own output. Fast: the config errors stop before any simulation.
set -u
G="$1"; SRC="$2"; W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
fail=0; pass=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
OLD="$W/x/fit.yaml"
# The previous result set: a sentinel every failed run must leave as it was.
mkdir -p "$W/x" && echo "old result" > "$OLD" && echo "old report" > "$W/x/report.txt"
intact() { [ "$(cat "$OLD" 2>/dev/null)" = "old result" ] && [ "$(cat "$W/x/report.txt" 2>/dev/null)" = "old report" ]; }
# name, exit code wanted ("nz": any non-zero), then fixed strings the message must hold, "--", the command.
expect() {
  local name="$1" want="$2"; shift 2
  local pats=()
  while [ "$1" != "--" ]; do pats+=("$1"); shift; done; shift
  local out; out=$("$@" 2>&1); local rc=$?
  local why=""
  if [ "$want" = nz ]; then [ $rc -ne 0 ] || why="exit 0"; else [ $rc -eq "$want" ] || why="exit $rc, expected $want"; fi
  for p in "${pats[@]}"; do grep -qF -- "$p" <<<"$out" || why="$why; no '$p'"; done
  intact || why="$why; the old result set changed"
  if [ -z "$why" ]; then ok; else bad "$name ($why): $(head -c 600 <<<"$out")"; fi
}
cp "$SRC/configs/orthosis.yaml" "$W/o.yaml"
sed -i "s#../datasets/synthetic_orthosis.csv#$W/trial.csv#" "$W/o.yaml"
"$G" simulate "$W/o.yaml" --out "$W/trial.csv" --seed 3 >/dev/null 2>&1 || bad "simulate the trial"
F=(fit "$W/o.yaml" --out "$W/x" --quiet)

# --- physical values of the model (issue: e in (0, 1], cN > 0 finite, mu >= 0, springs >= 0) ---
expect e_above_one 2 "o.yaml: model.contact.heel.e" "(0, 1]" "found 1.5" "from --set" -- "$G" "${F[@]}" --set model.contact.heel.e=1.5
expect e_negative 2 "model.contact.heel.e" "found -0.1" -- "$G" "${F[@]}" --set model.contact.heel.e=-0.1
expect cN_zero 2 "model.contact.heel.cN" "> 0" "found 0" -- "$G" "${F[@]}" --set model.contact.heel.cN=0
expect cN_nan 2 "model.contact.heel.cN" "> 0" "found nan" -- "$G" "${F[@]}" --set model.contact.heel.cN=.nan
expect cN_inf 2 "model.contact.forefoot.cN" "found inf" -- "$G" "${F[@]}" --set model.contact.forefoot.cN=.inf
expect mu_negative 2 "model.contact.heel.mu_st" ">= 0" "found -1" -- "$G" "${F[@]}" --set model.contact.heel.mu_st=-1
expect mu_sl_negative 2 "model.contact.forefoot.mu_sl" ">= 0" "found -0.5" -- "$G" "${F[@]}" --set model.contact.forefoot.mu_sl=-0.5
expect metatarsal_k_negative 2 "model.metatarsal.k" ">= 0" "found -300" -- "$G" "${F[@]}" --set model.metatarsal.k=-300
expect alpha_nan 2 "model.alpha" "found nan" -- "$G" "${F[@]}" --set model.alpha=.nan
expect output_dt_zero 2 "model.output_dt" "> 0" "found 0" -- "$G" "${F[@]}" --set model.output_dt=0
# --- integrator ---
expect rtol_zero 2 "model.integrator.rtol" "(0, 1)" "found 0" -- "$G" "${F[@]}" --set model.integrator.rtol=0
expect atol_negative 2 "model.integrator.atol" "> 0" "found -1" -- "$G" "${F[@]}" --set model.integrator.atol=-1
expect max_steps_one 2 "model.integrator.max_steps" "[100," "found 1" -- "$G" "${F[@]}" --set model.integrator.max_steps=1
expect max_steps_huge 2 "model.integrator.max_steps" "found 1e+308" -- "$G" "${F[@]}" --set model.integrator.max_steps=1e308
# --- free coordinates: the stance ankle (right here) must be free; a scalar is not a list ---
expect free_wrong_ankle 2 "o.yaml: model.free" "stance ankle" "found [ankle_l]" -- "$G" "${F[@]}" --set 'model.free=[ankle_l]'
expect free_empty 2 "model.free" "stance ankle" "found []" -- "$G" "${F[@]}" --set 'model.free=[]'
expect free_scalar 2 "model.free" "expected a list" "'ankle_r'" -- "$G" "${F[@]}" --set model.free=ankle_r
expect free_unknown 2 "model.free" "did you mean" "'ankle_q'" -- "$G" "${F[@]}" --set 'model.free=[ankle_*, ankle_q]'
# --- search budgets and seeds: whole numbers in range, never an undefined cast ---
expect starts_huge 2 "o.yaml: search.starts" "whole number in [1," "found 1e+308" -- "$G" "${F[@]}" --set search.starts=1e308
expect starts_nan 2 "search.starts" "found nan" -- "$G" "${F[@]}" --set search.starts=.nan
expect starts_fraction 2 "search.starts" "found 2.5" -- "$G" "${F[@]}" --set search.starts=2.5
expect max_evals_negative 2 "search.max_evals" "found -5" -- "$G" "${F[@]}" --set search.max_evals=-5
expect local_evals_zero 2 "search.local_max_evals" "found 0" -- "$G" "${F[@]}" --set search.local_max_evals=0
expect jacobian_unknown 2 "search.jacobian" "expected differences or sensitivities, found 'analytic'" -- "$G" "${F[@]}" --set search.jacobian=analytic
expect seed_negative 2 "search.seed" "[0, 4294967295]" "found -1" -- "$G" "${F[@]}" --set search.seed=-1
expect seed_too_big 2 "search.seed" "found 4294967296" -- "$G" "${F[@]}" --set search.seed=4294967296
expect threads_huge 2 "search.threads" "found 10000" -- "$G" "${F[@]}" --set search.threads=10000
expect max_time_negative 2 "search.max_time_s" ">= 0" "found -1" -- "$G" "${F[@]}" --set search.max_time_s=-1
expect penalty_zero 2 "objective.failure_penalty_deg" "> 0" "found 0" -- "$G" "${F[@]}" --set objective.failure_penalty_deg=0
expect profile_evals_zero 2 "report.profile_inner_evals" "found 0" -- "$G" "${F[@]}" --set report.profile_inner_evals=0
expect lrt_alpha_two 2 "diagnose.lrt_alpha" "(0, 1)" "found 2" -- "$G" diagnose "$W/o.yaml" --out "$W/x" --quiet --set diagnose.lrt_alpha=2
expect early_stop_word 2 "diagnose.stride_check_early_stop" "expected true or false" "found 'sometimes'" -- "$G" diagnose "$W/o.yaml" --out "$W/x" --quiet --set diagnose.stride_check_early_stop=sometimes
# --- a per-trial parameter (name@j) in a diagnosis: a fit trial's own, numbered as the diagnosis numbers them ---
sed -e "s#^  file: $W/trial.csv#  files: [$W/trial.csv, $W/trial.csv]#" -e '/^parameters:/a\  initial.ankle_velocity@1: {initial: 0.0, lower: -1.0, upper: 1.0}' \
  -e '/^  initial.ankle_velocity:/d' "$W/o.yaml" > "$W/o2.yaml"
expect per_trial_of_heldout 2 "o2.yaml: parameters.initial.ankle_velocity@1" "trial 1 is held out" -- "$G" diagnose "$W/o2.yaml" --out "$W/x" --quiet --set 'diagnose.heldout=[1]'
expect per_trial_after_heldout 2 "parameters.initial.ankle_velocity@1" "trial 0 is held out before trial 1" "list the held-out trials last" -- "$G" diagnose "$W/o2.yaml" --out "$W/x" --quiet --set 'diagnose.heldout=[0]'
# --- parameters: bounds inside the physical range ---
expect param_lower_unphysical 2 "parameters.alpha.lower" ">= 0" "found -1" -- "$G" "${F[@]}" --set parameters.alpha.lower=-1
expect param_upper_inf 2 "parameters.afo.k" "finite" -- "$G" "${F[@]}" --set parameters.afo.k.upper=.inf
# --- command-line flags ---
expect threads_flag_zero nz "--threads" "0" "1 to 1024" -- "$G" "${F[@]}" --threads 0
expect threads_flag_huge nz "--threads" "10000" "1 to 1024" -- "$G" "${F[@]}" --threads 10000
expect seed_flag_negative nz "--seed" "-1" -- "$G" "${F[@]}" --seed -1
expect noise_flag_nan 2 "--noise-deg" ">= 0" "found nan" -- "$G" simulate "$W/o.yaml" --out "$W/n.csv" --noise-deg nan
[ ! -e "$W/n.csv" ] && ok || bad "noise_flag_nan wrote a trial"
# --- synthetic section ---
expect pattern_rate_huge 2 "synthetic.pattern.rate" "found 1000000000" -- "$G" simulate "$W/o.yaml" --out "$W/n.csv" --set synthetic.pattern.rate=1e9
expect noise_negative 2 "synthetic.noise_deg" ">= 0" "found -1" -- "$G" simulate "$W/o.yaml" --out "$W/n.csv" --set synthetic.noise_deg=-1
expect synthetic_seed_negative 2 "synthetic.seed" "found -3" -- "$G" simulate "$W/o.yaml" --out "$W/n.csv" --set synthetic.seed=-3
# --- YAML itself: the file and the key or line, and --set named ---
expect set_not_yaml 2 "--set model.alpha=[1," "not valid YAML" -- "$G" "${F[@]}" --set 'model.alpha=[1,'
expect bad_boolean 2 "model.afo.worn" "true or false" "found 'maybe'" -- "$G" "${F[@]}" --set model.afo.worn=maybe
mkdir -p "$W/dir.yaml"
expect config_is_folder 2 "dir.yaml" "expected a YAML config file, found a directory" -- "$G" fit "$W/dir.yaml" --out "$W/x"
# --- trial values: finite numbers in every sample the model interpolates, a positive subject mass ---
# Columns by name (the header line after the '#' metadata).
edit_csv() {  # in, out, column, row (data row, 0-based), value
  awk -F, -v OFS=, -v col="$3" -v row="$4" -v val="$5" '
    /^#/ {print; next}
    !h {for (i = 1; i <= NF; i++) if ($i == col || index($i, col "[") == 1) c = i; h = 1; print; next}
    {if (n == row) $c = val; n++; print}' "$1" > "$2"
}
csv_cfg() { sed "s#$W/trial.csv#$1#" "$W/o.yaml" > "$2"; }
edit_csv "$W/trial.csv" "$W/t_nan.csv" ankle_r 40 nan; csv_cfg "$W/t_nan.csv" "$W/c_nan.yaml"
expect trial_nan_ankle 2 "t_nan.csv" "column ankle_r" "expected finite numbers" "found nan at sample 40" -- "$G" fit "$W/c_nan.yaml" --out "$W/x" --quiet
edit_csv "$W/trial.csv" "$W/t_inf.csv" ankle_moment_r 45 inf; csv_cfg "$W/t_inf.csv" "$W/c_inf.yaml"
expect trial_inf_moment 2 "t_inf.csv" "column ankle_moment_r" "found inf at sample 45" -- "$G" fit "$W/c_inf.yaml" --out "$W/x" --quiet
edit_csv "$W/trial.csv" "$W/t_hip.csv" hip_r 30 nan; csv_cfg "$W/t_hip.csv" "$W/c_hip.yaml"
expect trial_nan_hip 2 "t_hip.csv" "column hip_r" "found nan at sample 30" -- "$G" fit "$W/c_hip.yaml" --out "$W/x" --quiet
edit_csv "$W/trial.csv" "$W/t_empty.csv" knee_r 12 ""; csv_cfg "$W/t_empty.csv" "$W/c_empty.yaml"
expect trial_empty_field 2 "t_empty.csv" -- "$G" fit "$W/c_empty.yaml" --out "$W/x" --quiet
sed 's/^# subject_mass: .*/# subject_mass: nan/' "$W/trial.csv" > "$W/t_mass.csv"; csv_cfg "$W/t_mass.csv" "$W/c_mass.yaml"
expect trial_mass_nan 2 "t_mass.csv" "subject_mass" "> 0" "found nan" -- "$G" fit "$W/c_mass.yaml" --out "$W/x" --quiet
sed 's/^# subject_mass: .*/# subject_mass: -72/' "$W/trial.csv" > "$W/t_mneg.csv"; csv_cfg "$W/t_mneg.csv" "$W/c_mneg.yaml"
expect trial_mass_negative 2 "t_mneg.csv" "subject_mass" "found -72" -- "$G" fit "$W/c_mneg.yaml" --out "$W/x" --quiet
# A driven coordinate the trial lacks: every simulation fails, so the fit did not happen (and says why).
awk -F, -v OFS=, '/^#/ {print; next} !h {for (i = 1; i <= NF; i++) if (index($i, "hip_l[") == 1) c = i; h = 1}
  {s = ""; for (i = 1; i <= NF; i++) if (i != c) s = s (s == "" ? "" : ",") $i; print s}' "$W/trial.csv" > "$W/t_nohip.csv"
csv_cfg "$W/t_nohip.csv" "$W/c_nohip.yaml"
expect trial_missing_column 2 "the fit did not happen" "every one of its" "hip_l" -- "$G" fit "$W/c_nohip.yaml" --out "$W/x" --quiet --set search.max_evals=20
# --- output paths: never through a link, never over a folder or an input, checked before computing ---
mkdir -p "$W/y" && echo keep > "$W/target.txt" && ln -s "$W/target.txt" "$W/y/fit.yaml"
expect out_symlink 2 "y/fit.yaml" "symbolic link" -- "$G" fit "$W/o.yaml" --out "$W/y" --quiet
[ "$(cat "$W/target.txt")" = keep ] && [ -L "$W/y/fit.yaml" ] && ok || bad "out_symlink replaced the link or its target"
mkdir -p "$W/z/report.txt"
expect out_folder_in_place 2 "z/report.txt" "found a folder" -- "$G" fit "$W/o.yaml" --out "$W/z" --quiet
cp "$W/trial.csv" "$W/trial_keep.csv"
expect out_is_input 2 "would overwrite an input file" -- "$G" fit "$W/o.yaml" --out "$W/trial.csv" --quiet
cmp -s "$W/trial.csv" "$W/trial_keep.csv" && ok || bad "out_is_input changed the trial"
expect simulate_over_config 2 "would overwrite an input file" -- "$G" simulate "$W/o.yaml" --out "$W/o.yaml"
ln -s "$W/target.txt" "$W/link.csv"
expect simulate_symlink 2 "link.csv" "symbolic link" -- "$G" simulate "$W/o.yaml" --out "$W/link.csv"
[ "$(cat "$W/target.txt")" = keep ] && ok || bad "simulate_symlink wrote through the link"
expect simulate_no_folder 2 "nodir/x.csv" "expected a writable folder" "does not exist" -- "$G" simulate "$W/o.yaml" --out "$W/nodir/x.csv"
expect diagnose_out_under_file 2 "cannot be created" -- "$G" diagnose "$W/o.yaml" --out "$W/trial.csv/sub" --quiet
# --- a fit.yaml with a key missing names the file and the key ---
printf 'gaitid_fit: 1\nrmse_deg: 1\n' > "$W/partial.yaml"
expect fit_yaml_missing_key 2 "partial.yaml: rmse_initial_deg" "missing" -- "$G" report "$W/partial.yaml"
# A fit.yaml that is one word (a scalar at the top: found by tests/config/fuzz_config, where yaml-cpp's
# own "operator[] call on a scalar" leaked without the file's name).
printf 'subject01.yaml writes\n' > "$W/scalar.yaml"
expect fit_yaml_scalar 2 "scalar.yaml: not a gaitid fit.yaml" "mapping" -- "$G" report "$W/scalar.yaml"

# --- a C3D that never ends (/dev/zero) is refused at once, not read to std::bad_alloc ---
ln -s /dev/zero "$W/zero.c3d"
expect c3d_device 2 "zero.c3d" "expected a regular C3D file" "found a device" -- "$G" inspect "$W/zero.c3d"
# --- search.max_time_s bounds the profile and the diagnosis too ---
"$G" fit "$W/o.yaml" --out "$W/budget" --quiet --threads 2 --set search.max_time_s=0.5 >/dev/null 2>&1; rc=$?
[ $rc -eq 0 ] && grep -q "not profiled: the time budget (search.max_time_s) ran out" "$W/budget/report.txt" && ! grep -q "ci95_profile" "$W/budget/fit.yaml" \
  && ok || bad "max_time_s: exit $rc, the profile was not cut: $(grep -i profile "$W/budget/report.txt" | head -3)"
"$G" diagnose "$W/o.yaml" --out "$W/dbudget" --quiet --threads 2 --set search.max_time_s=0.5 >/dev/null 2>&1; rc=$?
[ $rc -eq 0 ] && grep -q "^  cause: interrupted" "$W/dbudget/diagnosis.yaml" && grep -q "not run: the time budget" "$W/dbudget/diagnosis.txt" \
  && ok || bad "diagnose max_time_s: exit $rc, verdict $(grep -A1 '^verdict' "$W/dbudget/diagnosis.yaml" 2>&1 | tail -1)"

# --- signals: stop the search, write the best point marked interrupted, exit 128 + n ---
# A long search (a budget it does not reach in seconds); the signal goes once the progress line shows
# evaluations, so a best point exists.
signal_run() {  # signal, exit code, folder
  local sig="$1" want="$2" d="$3"
  "$G" fit "$W/o.yaml" --out "$d" --threads 2 --set search.max_evals=200000 --set search.starts=400 --set search.local_max_evals=500 \
    2> "$d.err" > "$d.out" &
  local pid=$!
  for _ in $(seq 1 300); do grep -q "evaluations *[1-9]" "$d.err" 2>/dev/null && break; sleep 0.1; done
  sleep 0.3
  kill -"$sig" $pid
  wait $pid; local rc=$?
  [ $rc -eq "$want" ] && grep -q "^interrupted: true" "$d/fit.yaml" 2>/dev/null && grep -q "INTERRUPTED" "$d/report.txt" 2>/dev/null \
    && ok || bad "signal $sig: exit $rc (expected $want), fit.yaml interrupted: $(grep '^interrupted' "$d/fit.yaml" 2>&1)"
  ls -a "$d" | grep -q '\.tmp\.' && bad "signal $sig left temporary files" || ok
}
signal_run TERM 143 "$W/sig_term"
signal_run HUP 129 "$W/sig_hup"
signal_run INT 130 "$W/sig_int"
# An interrupted diagnosis says interrupted, never none.
"$G" diagnose "$W/o.yaml" --out "$W/dsig" --threads 2 2> "$W/dsig.err" > /dev/null &
pid=$!
for _ in $(seq 1 300); do grep -q "baseline fit" "$W/dsig.err" 2>/dev/null && break; sleep 0.1; done
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 143 ] && grep -q "^  cause: interrupted" "$W/dsig/diagnosis.yaml" && ! grep -q "^  cause: none" "$W/dsig/diagnosis.yaml" \
  && ok || bad "diagnose SIGTERM: exit $rc, verdict $(grep -A1 '^verdict' "$W/dsig/diagnosis.yaml" 2>&1 | tail -1)"
# A second signal exits at once: two in a row, no result written by the second.
"$G" fit "$W/o.yaml" --out "$W/sig2" --threads 2 --set search.max_evals=200000 --set search.starts=400 2> "$W/sig2.err" > /dev/null &
pid=$!
for _ in $(seq 1 300); do grep -q "evaluations *[1-9]" "$W/sig2.err" 2>/dev/null && break; sleep 0.1; done
kill -INT $pid; kill -INT $pid
wait $pid; rc=$?
[ $rc -eq 130 ] && ok || bad "second SIGINT: exit $rc, expected 130"

echo "bad inputs: $pass passed, $fail failed"
[ $fail -eq 0 ]

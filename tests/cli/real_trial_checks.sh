#!/usr/bin/env bash
# Real trials made fit-ready (read in place from $GAITID_DATA_DIR, default ../shared/datasets):
# the kinematic replay (the source's "Reader" check: every coordinate driven, the feet must neither
# sink into the floor nor slide on the belt) of subject01 with its marker foot geometry, and a
# SYNTHETIC orthosis trial built from subject01's real barefoot trial (measured kinematics and moment,
# moment x alpha plus an AFO spring, 0.3 deg noise) whose known k and alpha the fit must recover.
set -u
G="$1"; SRC="$2"; W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
D="${GAITID_DATA_DIR:-$SRC/../shared/datasets}"
if [ ! -d "$D/opensim_subject01" ] || [ ! -d "$D/moore2015_s15" ]; then
  case "${CI:-}" in true|TRUE|True|1) echo "FAIL: shared datasets missing at $D (CI=true)"; exit 1;; esac
  echo "SKIP: shared datasets missing at $D"; exit 77
fi
export GAITID_DATA_DIR="$D"
fail=0; pass=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
le() { awk -v a="$1" -v b="$2" 'BEGIN{exit !(a<=b)}'; }
expect_error() {  # name, pattern, command...
  local name="$1" pat="$2"; shift 2
  local out; out=$("$@" 2>&1); local rc=$?
  if [ $rc -ne 0 ] && grep -qF -- "$pat" <<<"$out"; then ok; else bad "$name (rc=$rc): $out"; fi
}
# Replay of subject01 (spheres from the foot markers, toes from the toe-tip marker): the welded-toe,
# raw-marker geometry sank the toes 17 mm and slid them 35 mm; a consistent trial stays within a few mm.
"$G" inspect "$SRC/configs/subject01.yaml" --out "$W/s01.yaml" > "$W/s01.txt" 2>&1 || bad "inspect subject01: $(cat "$W/s01.txt")"
p=$(awk '/^  max_penetration_mm:/{print $2; exit}' "$W/s01.yaml"); s=$(awk '/^  max_slide_mm:/{print $2; exit}' "$W/s01.yaml")
le "${p:-99}" 5 && le "${s:-99}" 5 && ok || bad "subject01 replay penetration '$p' mm, slide '$s' mm (expected <= 5)"
# Moore 2015 (no markers; pelvis tilt, ankle zero and pelvis height calibrated). Over the right stance
# windows the right foot neither sinks nor slides (pelvis_height: stance_side): 0.2-0.3 mm and 4.5 mm;
# stance_foot's blend of both feet left 19-21 mm and 19-31 mm there (and before the calibrations, 53-58 mm).
"$G" inspect "$SRC/configs/moore2015.yaml" --out "$W/m.yaml" > "$W/m.txt" 2>&1 || bad "inspect moore2015: $(cat "$W/m.txt")"
p=$(awk '/^  max_penetration_mm:/{print $2; exit}' "$W/m.yaml"); s=$(awk '/^  max_slide_mm:/{print $2; exit}' "$W/m.yaml")
le "${p:-99}" 1 && le "${s:-99}" 6 && ok || bad "moore2015 replay penetration '$p' mm, slide '$s' mm (expected <= 1 and <= 6)"
"$G" inspect "$SRC/configs/moore2015.yaml" --set trial.pelvis_height=stance_foot --out "$W/mb.yaml" > /dev/null 2>&1
p=$(awk '/^  max_penetration_mm:/{print $2; exit}' "$W/mb.yaml")
awk -v p="${p:-0}" 'BEGIN{exit !(p > 10)}' && ok || bad "moore2015 with stance_foot: penetration '$p' mm, expected the blend's > 10 mm (is stance_side doing anything?)"
# Real barefoot fits that carry the body (issue 12): pelvis translations free, the other foot's measured
# GRF applied, fitted to the ankle angle and the stance foot's vertical and fore-aft GRF (channel variances
# by maximum likelihood). Per trial: fit.yaml trials[].grf.vertical.{rmse_bw, impulse_ratio}, grf.fore_aft.rmse_bw.
grf_of() {  # fit.yaml -> one line per trial: vertical rmse_bw, impulse ratio, fore-aft rmse_bw
  awk '/^      vertical:/{v=1; f=0} /^      fore_aft:/{f=1; v=0} v&&/rmse_bw:/{vb=$2} v&&/impulse_ratio:/{im=$2}
       f&&/rmse_bw:/{print vb, im, $2; f=0}' "$1"
}
# Moore strides 2-4 (the left foot's GRF applied, no foot markers, a constant pelvis tilt): measured
# ankle 2.97 deg; vertical 15.7 / 19.4 / 13.1 % body weight, impulse 0.94-0.95, fore-aft 23-25 %. Over
# search seeds 1-3 the worst stride's vertical GRF was 19-28 %; with the pelvis driven (the earlier
# split) 109-138 %. The bounds hold the seeds' spread.
"$G" fit "$SRC/configs/moore2015.yaml" --out "$W/mf" --quiet --threads 2 > /dev/null 2>&1 || bad "fit moore2015"
r=$(awk '/^rmse_deg:/{print $2; exit}' "$W/mf/fit.yaml")
le "${r:-99}" 3.5 && ok || bad "moore2015 strides 2-4: ankle RMSE '$r' deg (expected <= 3.5)"
n=0; while read -r vb im fb; do
  n=$((n+1))
  { le "$vb" 0.30 && le "$fb" 0.30 && awk -v i="$im" 'BEGIN{exit !(i>0.9 && i<1.1)}'; } && ok \
    || bad "moore2015 stride $n: vertical GRF $vb BW, impulse ratio $im, fore-aft $fb BW (expected <= 0.30, 0.9-1.1, <= 0.30)"
done < <(grf_of "$W/mf/fit.yaml")
[ "$n" = 3 ] && ok || bad "moore2015: expected GRF figures for 3 trials in fit.yaml, found $n"
grep -q "^  method: ar1" "$W/mf/fit.yaml" && ok || bad "moore2015: intervals not from the AR(1) sandwich (uncertainty.method)"
# The fitted model on strides 5-7, which the fit never saw (--fixed-from).
"$G" fit "$SRC/configs/moore2015.yaml" --set 'trial.strides=[5, 6, 7]' --fixed-from "$W/mf/fit.yaml" --out "$W/mv" --quiet > /dev/null 2>&1 \
  || bad "evaluate moore2015 strides 5-7 with --fixed-from"
r=$(awk '/^rmse_deg:/{print $2; exit}' "$W/mv/fit.yaml"); e=$(awk '/^evaluations:/{print $2; exit}' "$W/mv/fit.yaml")
le "${r:-99}" 3.5 && [ "${e:-0}" = 1 ] && ok || bad "moore2015 held-out strides 5-7: RMSE '$r' deg in '$e' evaluations (expected <= 3.5 in 1)"
while read -r vb im fb; do
  le "$vb" 0.30 && ok || bad "moore2015 held-out stride: vertical GRF $vb BW (expected <= 0.30)"
done < <(grf_of "$W/mv/fit.yaml")
# subject01's right stance (markers, OpenSim's segments): measured ankle 1.96 deg, vertical GRF 9.1 % body
# weight (r 0.96), impulse 1.01, fore-aft 10.0 % (pelvis driven: 47 % and r 0.23); search seeds 1-3:
# 8.7-9.1 %. With the GRF term switched off the fit lands at 0.3-0.6 deg but 19.6-23.1 % body weight
# (seeds 1-3): the GRF term, not the split alone, meets the vertical bound. The vertical bound holds for the
# shipped 16-start search only: with 32 starts the likelihood finds a better minimum (sum of ln RMSE 9.11 ->
# 8.48) at ankle 0.52 deg and 13.7 % body weight, and a rounding-level change of the drivers sent seeds 1-3 to
# 12.3, 14.0 and 9.2 % (README, "subject01's GRF figure is a local minimum").
"$G" fit "$SRC/configs/subject01.yaml" --out "$W/sf" --quiet --threads 2 > /dev/null 2>&1 || bad "fit subject01"
r=$(awk '/^rmse_deg:/{print $2; exit}' "$W/sf/fit.yaml")
le "${r:-99}" 2.5 && ok || bad "subject01: ankle RMSE '$r' deg (expected <= 2.5)"
read -r vb im fb < <(grf_of "$W/sf/fit.yaml")
{ le "${vb:-9}" 0.12 && le "${fb:-9}" 0.14 && awk -v i="${im:-0}" 'BEGIN{exit !(i>0.95 && i<1.05)}'; } && ok \
  || bad "subject01: vertical GRF $vb BW, impulse ratio $im, fore-aft $fb BW (expected <= 0.12, 0.95-1.05, <= 0.14)"
"$G" fit "$SRC/configs/subject01.yaml" --set objective.grf_y.use=false --set objective.grf_x.use=false --out "$W/sn" --quiet --threads 2 > /dev/null 2>&1 \
  || bad "fit subject01 without the GRF term"
read -r vb im fb < <(grf_of "$W/sn/fit.yaml")
awk -v v="${vb:-0}" 'BEGIN{exit !(v > 0.14)}' && ok || bad "subject01 without the GRF term: vertical GRF $vb BW, expected above 0.14 (the GRF term's bound is then missed)"
# rmse_initial_deg is the ankle angle's RMSE at the config's initial values, whatever the weighting: the
# likelihood fit's equals the initial cost of the fit whose one channel is the ankle times that channel's
# sigma (another code path: that cost is the ankle's RMS residual in sigma units). Before, it was the
# likelihood fit's cost (3.51, where the ankle is 7.01 deg off).
ri=$(awk '/^rmse_initial_deg:/{print $2; exit}' "$W/sf/fit.yaml"); ci=$(awk '/^cost_initial:/{print $2; exit}' "$W/sn/fit.yaml")
sa=$(awk '/^channels:/{c=1} c&&/^  ankle:/{a=1} a&&/sigma:/{print $2; exit}' "$W/sn/fit.yaml")
awk -v a="${ri:-nan}" -v b="${ci:-nan}" -v s="${sa:-nan}" 'BEGIN{exit !(b > 0 && s > 0 && (a-b*s)^2 < (1e-9*a)^2)}' && ok \
  || bad "subject01: likelihood fit's rmse_initial_deg '$ri' against the ankle-only fit's initial cost '$ci' x sigma '$sa'"
# Synthetic orthosis trial from the real barefoot trial: labelled SYNTHETIC, then (k, alpha) recovered.
"$G" simulate "$SRC/configs/orthosis_subject01.yaml" --out "$W/orth.csv" --seed 1 > "$W/sim.txt" 2>&1 || bad "simulate: $(cat "$W/sim.txt")"
grep -q "^# provenance: SYNTHETIC (gaitid simulate from the measured trial" "$W/orth.csv" && ok || bad "synthetic trial not labelled SYNTHETIC"
grep -q "^# orthosis: true" "$W/orth.csv" && ok || bad "synthetic trial not marked as an orthosis trial"
# The window starts on a sample (the fit compares at the trial's own 60 Hz samples; measured trial: 0.618 s).
grep -q "^# stance_start: 0.6333333" "$W/orth.csv" && ok || bad "stance start not moved onto the sample at 0.6333 s: $(grep '^# stance_start' "$W/orth.csv")"
# synthetic.truth.<dotted name> from --set (was read as synthetic.truth.afo: {k: ...}, an unknown parameter).
"$G" simulate "$SRC/configs/orthosis_subject01.yaml" --out "$W/orth80.csv" --set synthetic.truth.afo.k=80 --set synthetic.truth.alpha=0.7 > "$W/sim80.txt" 2>&1 \
  && grep -q "truth: afo.k=80 alpha=0.7;" "$W/orth80.csv" && ok || bad "--set synthetic.truth.afo.k=80: $(cat "$W/sim80.txt")"
"$G" fit "$SRC/configs/orthosis_subject01_fit.yaml" --set "trial.file=$W/orth.csv" --out "$W/fit" --quiet --threads 1 > /dev/null 2>&1 || bad "fit of the synthetic orthosis trial"
read -r k klo khi < <(awk '/^  afo.k:/{f=1} f&&/value:/{v=$2} f&&/ci95:/{gsub(/[\[\],]/," "); print v, $2, $3; exit}' "$W/fit/fit.yaml")
read -r a alo ahi < <(awk '/^  alpha:/{f=1} f&&/value:/{v=$2} f&&/ci95:/{gsub(/[\[\],]/," "); print v, $2, $3; exit}' "$W/fit/fit.yaml")
# truth (configs/orthosis_subject01.yaml): afo.k 50, alpha 0.85
awk -v k="${k:-0}" 'BEGIN{exit !(k>45 && k<55)}' && ok || bad "k $k (truth 50, within 10 %)"
awk -v a="${a:-0}" 'BEGIN{exit !(a>0.82 && a<0.88)}' && ok || bad "alpha $a (truth 0.85, within 0.03)"
awk -v l="${klo:-1e9}" -v h="${khi:--1}" -v al="${alo:-9}" -v ah="${ahi:--9}" 'BEGIN{exit !(l<=50 && 50<=h && al<=0.85 && 0.85<=ah)}' && ok \
  || bad "95 % intervals k [$klo, $khi], alpha [$alo, $ahi] do not cover the truth"
# The profile-likelihood intervals (report.profile_max_free: 3 by default) in fit.yaml hold the truth too.
read -r pklo pkhi < <(awk '/^  afo.k:/{f=1} f&&/ci95_profile:/{gsub(/[\[\],]/," "); print $2, $3; exit}' "$W/fit/fit.yaml")
awk -v l="${pklo:-1e9}" -v h="${pkhi:--1}" 'BEGIN{exit !(l<=50 && 50<=h)}' && ok || bad "profile interval of k [$pklo, $pkhi] does not hold 50"
expect_error base_unknown "expected pattern (gaitid's gait pattern) or trial" "$G" simulate "$SRC/configs/orthosis_subject01.yaml" --out "$W/x.csv" --set synthetic.base=trail
[ ! -e "$W/x.csv" ] && ok || bad "a failed simulate left its output"
# Several strides: five SYNTHETIC orthosis strides from Moore 2015's real barefoot strides 2-6 (one CSV
# each), fitted together (one k and alpha). Seed 1 gives k 47.4 (Jacobian interval [44.3, 50.6], profile
# [43.5, 50.8]), alpha 0.882 (RMSE 0.3024 deg). The cost is flat along a valley with small jumps: with
# CVODES' stability-limit detection on (tried and reverted, noted on issue 4) the same seed went to
# k 45.2 at the same cost, whose Jacobian interval [42.2, 48.5] missed 50 while the profile interval
# [42.4, 50.1], which follows the cost, held it; so k's interval is checked on the profile. alpha is
# checked within 0.05; over 10 seeds per case see
# gaitid_coverage --config configs/orthosis_moore2015.yaml --real-trial (noted on issue 4).
"$G" simulate "$SRC/configs/orthosis_moore2015.yaml" --out "$W/om.csv" --seed 1 > "$W/om.txt" 2>&1 || bad "simulate moore strides: $(cat "$W/om.txt")"
n=$(ls "$W"/om_*.csv 2>/dev/null | wc -l); [ "$n" -eq 5 ] && ok || bad "expected 5 stride files om_0..om_4.csv, found $n"
grep -q "^# provenance: SYNTHETIC (gaitid simulate from the measured trial 'moore2015_s15_stride4'" "$W/om_2.csv" && ok || bad "stride file not labelled with its measured stride"
"$G" fit "$SRC/configs/orthosis_moore2015_fit.yaml" --set "trial.files=[$W/om_0.csv, $W/om_1.csv, $W/om_2.csv, $W/om_3.csv, $W/om_4.csv]" \
  --out "$W/fitm" --quiet --threads 2 > /dev/null 2>&1 || bad "fit of the synthetic orthosis strides"
read -r k klo khi < <(awk '/^  afo.k:/{f=1} f&&/value:/{v=$2} f&&/ci95_profile:/{gsub(/[\[\],]/," "); print v, $2, $3; exit}' "$W/fitm/fit.yaml")
read -r a alo ahi < <(awk '/^  alpha:/{f=1} f&&/value:/{v=$2} f&&/ci95:/{gsub(/[\[\],]/," "); print v, $2, $3; exit}' "$W/fitm/fit.yaml")
awk -v k="${k:-0}" 'BEGIN{exit !(k>45 && k<55)}' && ok || bad "strides: k $k (truth 50, within 10 %)"
awk -v a="${a:-0}" 'BEGIN{exit !(a>0.80 && a<0.90)}' && ok || bad "strides: alpha $a (truth 0.85, within 0.05)"
awk -v l="${klo:-1e9}" -v h="${khi:--1}" 'BEGIN{exit !(l<=50 && 50<=h)}' && ok || bad "strides: 95 % profile interval of k [$klo, $khi] does not hold 50"
awk -v l="${klo:-0}" -v h="${khi:-1e9}" 'BEGIN{exit !(h/l < 1.3)}' && ok || bad "strides: k interval [$klo, $khi] not narrower than one stance's (about 30-68)"
expect_error mtp_from_bad "expected markers or floor" "$G" inspect "$SRC/configs/subject01.yaml" --set trial.columns.mtp_r.from=toes
echo "real trial checks: $pass passed, $fail failed"
[ $fail -eq 0 ]

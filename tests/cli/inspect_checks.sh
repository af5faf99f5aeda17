#!/usr/bin/env bash
# gaitid inspect on the real public trials (read in place from $GAITID_DATA_DIR, default
# ../shared/datasets): stance windows against independent references (the dataset README's
# published events for subject01, the C3D file's own EVENT group for Qualisys.c3d), the YAML
# written by --out, and bad input (missing file, wrong column, a window without a heel strike).
set -u
G="$1"; SRC="$2"; W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
D="${GAITID_DATA_DIR:-$SRC/../shared/datasets}"
if [ ! -d "$D/opensim_subject01" ] || [ ! -f "$D/c3d/Qualisys.c3d" ]; then
  case "${CI:-}" in true|TRUE|True|1) echo "FAIL: shared datasets missing at $D (CI=true)"; exit 1;; esac
  echo "SKIP: shared datasets missing at $D"; exit 77
fi
export GAITID_DATA_DIR="$D"
fail=0; pass=0
ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN{d=a-b; if(d<0)d=-d; exit !(d<=t)}'; }
expect_error() {  # name, pattern, command...
  local name="$1" pat="$2"; shift 2
  local out; out=$("$@" 2>&1); local rc=$?
  if [ $rc -ne 0 ] && grep -qF -- "$pat" <<<"$out"; then ok; else bad "$name (rc=$rc): $out"; fi
}
# subject01: the README's events from the vertical GRF (> 20 N): right 0.618-1.410 s, left 1.247-2.018 s.
"$G" inspect "$SRC/configs/subject01.yaml" --out "$W/s01.yaml" > "$W/s01.txt" 2>&1 || bad "inspect subject01: $(cat "$W/s01.txt")"
r=$(awk '/^stance:/{f=1} f&&/^  right:/{getline; gsub(/[][,-]/," "); print $1, $2; exit}' "$W/s01.yaml")
l=$(awk '/^stance:/{f=1} f&&/^  left:/{getline; gsub(/[][,-]/," "); print $1, $2; exit}' "$W/s01.yaml")
set -- $r; { near "${1:-0}" 0.618 0.005 && near "${2:-0}" 1.410 0.005; } && ok || bad "subject01 right stance '$r' (README: 0.618-1.410 s)"
set -- $l; { near "${1:-0}" 1.247 0.005 && near "${2:-0}" 2.018 0.005; } && ok || bad "subject01 left stance '$l' (README: 1.247-2.018 s)"
grep -q "^  max_penetration_mm: " "$W/s01.yaml" && grep -q "^  max_slide_mm: " "$W/s01.yaml" && ok || bad "subject01 --out lacks replay.max_penetration_mm / max_slide_mm"
# The belt speed the README and PROBE.md give (about -1.13 m/s) from the heel marker.
b=$(grep -o "belt speed: -[0-9.]*" "$W/s01.txt" | awk '{print $3}')
near "${b:-0}" -1.13 0.02 && ok || bad "subject01 belt speed '$b' (about -1.13 m/s)"
# Qualisys.c3d: plate contacts against the file's own EVENT group (heel strike / toe off per foot).
"$G" inspect "$D/c3d/Qualisys.c3d" --out "$W/q.yaml" > "$W/q.txt" 2>&1 || bad "inspect Qualisys: $(cat "$W/q.txt")"
# First event of a label after time $2 (the toe off that ends a contact follows its heel strike).
ev() { awk -v L="$1" -v A="${2:-0}" '$0 ~ "label: "L"," {gsub(/[{},]/," "); for(i=1;i<=NF;i++) if($i=="time:" && $(i+1)>A) {print $(i+1); exit}}' "$W/q.yaml"; }
win() { awk -v S="$1" '/^stance:/{f=1} f&&$0 ~ "^  "S":"{getline; gsub(/[][,-]/," "); print $1, $2; exit}' "$W/q.yaml"; }
set -- $(win left);  { near "${1:-0}" "$(ev LHS)" 0.02 && near "${2:-0}" "$(ev LTO "${1:-0}")" 0.02; } && ok || bad "Qualisys left contact '$*' vs LHS $(ev LHS) LTO $(ev LTO "${1:-0}")"
set -- $(win right); { near "${1:-0}" "$(ev RHS)" 0.02 && near "${2:-0}" "$(ev RTO "${1:-0}")" 0.02; } && ok || bad "Qualisys right contact '$*' vs RHS $(ev RHS) RTO $(ev RTO "${1:-0}")"
# Moore 2015: three strides become three trials.
n=$("$G" inspect "$SRC/configs/moore2015.yaml" 2>&1 | grep -c "^trial moore2015_s15_stride")
[ "$n" = 3 ] && ok || bad "moore2015: expected 3 stride trials, found $n"
# Bad input: each names the file or the column and exits non-zero, leaving no --out behind.
expect_error missing_file "does not exist" "$G" inspect "$W/nope.c3d" --out "$W/x.yaml"
expect_error missing_data_file "subject01_walk_IK_missing.mot' does not exist" "$G" inspect "$SRC/configs/subject01.yaml" \
  --set 'trial.files.coordinates=${data}/opensim_subject01/subject01_walk_IK_missing.mot' --out "$W/x.yaml"
expect_error wrong_column "column 'hip_flex_r' is not in" "$G" inspect "$SRC/configs/subject01.yaml" --set trial.columns.hip_r.column=hip_flex_r --out "$W/x.yaml"
expect_error wrong_column_lists "the file has: pelvis_tilt" "$G" inspect "$SRC/configs/subject01.yaml" --set trial.columns.hip_r.column=hip_flex_r
expect_error wrong_unit "stores hip_flexion_r in deg" "$G" inspect "$SRC/configs/subject01.yaml" --set trial.columns.hip_r.unit=rad
sed '/^  stance: 0/d' "$SRC/configs/subject01.yaml" > "$W/s01_window.yaml"
expect_error no_heel_strike "no heel strike of the right foot in [0.000, 0.300] s" "$G" inspect "$W/s01_window.yaml" --set 'trial.window=[0.0,0.3]' --out "$W/x.yaml"
expect_error unknown_key "did you mean 'trial.strides'" "$G" inspect "$SRC/configs/moore2015.yaml" --set trial.strdes=1
[ ! -e "$W/x.yaml" ] && ok || bad "a failed inspect left its --out file"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

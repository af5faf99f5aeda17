#!/usr/bin/env bash
# gaitid inspect on the real public trials (read in place from $GAITID_DATA_DIR, default
# ../shared/datasets): stance windows against independent references (the dataset README's
# published events for subject01, the C3D file's own EVENT group for Qualisys.c3d), the YAML
# written by --out, and bad input (missing file, wrong column, a window without a heel strike).
set -u
G="$1"; SRC="$2"; W=$(mktemp -d); trap 'rm -rf "$W"' EXIT
D="${GAITID_DATA_DIR:-$SRC/../shared/datasets}"
if [ ! -d "$D/opensim_subject01" ] || [ ! -f "$D/c3d/Qualisys.c3d" ] || [ ! -f "$D/gatk_2d/rawdata.txt" ]; then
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
# subject01 with events from the heel and toe-tip markers (trial.events: markers) against the README's
# force events: measured -18 / +18 ms (right), -30 / +24 ms (left); within two 60 Hz frames.
"$G" inspect "$SRC/configs/subject01.yaml" --set trial.events=markers --out "$W/s01m.yaml" > "$W/s01m.txt" 2>&1 || bad "inspect subject01 events=markers: $(cat "$W/s01m.txt")"
r=$(awk '/^stance:/{f=1} f&&/^  right:/{getline; gsub(/[][,-]/," "); print $1, $2; exit}' "$W/s01m.yaml")
l=$(awk '/^stance:/{f=1} f&&/^  left:/{getline; gsub(/[][,-]/," "); print $1, $2; exit}' "$W/s01m.yaml")
set -- $r; { near "${1:-0}" 0.618 0.035 && near "${2:-0}" 1.410 0.035; } && ok || bad "subject01 marker events right '$r' (force: 0.618-1.410 s)"
set -- $l; { near "${1:-0}" 1.247 0.035 && near "${2:-0}" 2.018 0.035; } && ok || bad "subject01 marker events left '$l' (force: 1.247-2.018 s)"
grep -q "^stance_source: .*heel and toe marker kinematics" "$W/s01m.yaml" && ok || bad "subject01 events=markers: stance source not the markers"
# ... and with no force file at all (files.grf and trial.grf removed): the same windows from the markers.
sed '/grf: \${data}/d; /^  grf: {r:/d; s|^  events: {on_threshold.*|  events: markers|' "$SRC/configs/subject01.yaml" > "$W/s01_nogrf.yaml"
"$G" inspect "$W/s01_nogrf.yaml" --out "$W/s01n.yaml" > "$W/s01n.txt" 2>&1 || bad "inspect subject01 without GRF: $(cat "$W/s01n.txt")"
r=$(awk '/^stance:/{f=1} f&&/^  right:/{getline; gsub(/[][,-]/," "); print $1, $2; exit}' "$W/s01n.yaml")
set -- $r; { near "${1:-0}" 0.618 0.035 && near "${2:-0}" 1.410 0.035; } && ok || bad "subject01 without GRF right '$r' (force: 0.618-1.410 s)"
! grep -q "file grf:" "$W/s01n.txt" && ok || bad "subject01 without GRF still reads a GRF file"
# gatk_2d (format gatk2d): the README's right stance 7.21-7.99 s and 8.41-9.18 s, its 22 missing marker
# samples near 7.38-7.57 s filled and reported, its belt speed (about 0.98 m/s), replay figures.
"$G" inspect "$SRC/configs/gatk2d.yaml" --out "$W/g.yaml" > "$W/g.txt" 2>&1 || bad "inspect gatk2d: $(cat "$W/g.txt")"
w=$(awk '/^stance:/{f=1} f&&/^  right:/{getline a; getline b; gsub(/[][,-]/," ",a); gsub(/[][,-]/," ",b); print a, b; exit}' "$W/g.yaml")
set -- $w; { near "${1:-0}" 7.21 0.015 && near "${2:-0}" 7.99 0.015 && near "${3:-0}" 8.41 0.015 && near "${4:-0}" 9.18 0.015; } && ok \
  || bad "gatk2d right stance '$w' (README: 7.21-7.99, 8.41-9.18 s)"
n=$(awk '/^gaps_filled:/{f=1; next} f&&/^  - /{split($0, a, ": "); split(a[3], b, " "); s+=b[1]; next} f{exit} END{print s+0}' "$W/g.yaml")
[ "$n" = 22 ] && ok || bad "gatk2d: $n marker values filled (README: 22 missing samples)"
grep -q "RLM.PosX: 4 samples 7.430-7.460 s filled" "$W/g.txt" && ok || bad "gatk2d: the RLM gap at 7.43-7.46 s is not reported"
b=$(grep -o "belt speed: -[0-9.]*" "$W/g.txt" | awk '{print $3}')
near "${b:-0}" -0.98 0.03 && ok || bad "gatk2d belt speed '$b' (README: about 0.98 m/s)"
grep -q "segments: thigh 0\.[34][0-9]* m, shank 0\.[34][0-9]* m" "$W/g.txt" && ok || bad "gatk2d: segment lengths missing or implausible"
grep -q "ankle moment r: gaitid planar inverse dynamics" "$W/g.txt" && ok || bad "gatk2d: the ankle moment's source is not reported"
p=$(awk '/^replay:/{f=1} f&&/^  max_penetration_mm:/{print $2; exit}' "$W/g.yaml")
awk -v p="${p:-99}" 'BEGIN{exit !(p>-50 && p<=10)}' && ok || bad "gatk2d replay penetration '$p' mm (expected at most 10)"
# A gap longer than trial.max_gap_s is refused with its column and time range.
expect_error gatk2d_long_gap "column 'RLM.PosX': expected gaps no longer than 0.045 s, found a gap of 4 missing samples at 7.43-7.46 s" \
  "$G" inspect "$SRC/configs/gatk2d.yaml" --set trial.max_gap_s=0.045 --out "$W/x.yaml"
sed '/^  stance: 0/d' "$SRC/configs/gatk2d.yaml" > "$W/g_window.yaml"
expect_error gatk2d_no_heel_strike "no heel strike of the right foot in [9.300, 9.900] s" "$G" inspect "$W/g_window.yaml" --set 'trial.window=[9.3,9.9]' --out "$W/x.yaml"
expect_error gatk2d_moment_column "rawdata.txt has no joint moments" "$G" inspect "$SRC/configs/gatk2d.yaml" --set 'trial.moments.r={column: FP2.MomZ}' 
expect_error gatk2d_marker "marker 'RTOE' is not in" "$G" inspect "$SRC/configs/gatk2d.yaml" --set trial.markers.met_r=RTOE
# stance: N beyond the windows found names the force file and lists the windows.
expect_error stance_beyond "stride 5 does not exist: $D/opensim_subject01/subject01_walk_grf.mot has 1 complete right stance windows" \
  "$G" inspect "$SRC/configs/subject01.yaml" --set trial.stance=5 --out "$W/x.yaml"
# A column of the wrong unit in the mapping: millimetres declared as metres (a copy of the IK file in
# the temporary folder with pelvis_ty in mm), and metres declared as millimetres.
awk 'BEGIN{OFS="\t"} /^endheader/{print; h=1; next} h==1&&/^time/{for(i=1;i<=NF;i++) if($i=="pelvis_ty") c=i; print; h=2; next} h==2{$c=$c*1000; print; next} {print}' \
  "$D/opensim_subject01/subject01_walk_IK.mot" > "$W/ik_mm.mot"
expect_error mm_as_m "column pelvis_ty of $W/ik_mm.mot has a median of 1027: that looks like millimetres, not metres" \
  "$G" inspect "$SRC/configs/subject01.yaml" --set "trial.files.coordinates=$W/ik_mm.mot" --out "$W/x.yaml"
expect_error m_as_mm "trial.columns.pelvis_ty: column pelvis_ty of" "$G" inspect "$SRC/configs/subject01.yaml" --set trial.columns.pelvis_ty.unit=mm
expect_error events_bad "expected markers, force or a mapping of thresholds, found 'marker'" "$G" inspect "$SRC/configs/subject01.yaml" --set trial.events=marker
[ ! -e "$W/x.yaml" ] && ok || bad "a failed inspect left its --out file"
# C3D as tables (--export): one row per frame / analog sample, metres and newtons in the lab frame, empty
# where a plate is unloaded; the largest plate-2 normal force is the one inspect reports (839.7 N).
Q="$D/c3d/Qualisys.c3d"
"$G" inspect "$Q" --export "$W/ex" > "$W/ex.txt" 2>&1 || bad "inspect --export: $(cat "$W/ex.txt")"
[ "$(head -1 "$W/ex/markers.csv" | cut -d, -f1-4)" = "time,L_IAS_x,L_IAS_y,L_IAS_z" ] && ok || bad "markers.csv header: $(head -1 "$W/ex/markers.csv" | cut -c1-80)"
[ "$(wc -l < "$W/ex/markers.csv")" = 341 ] && [ "$(wc -l < "$W/ex/plates.csv")" = 3401 ] && ok || bad "markers.csv / plates.csv rows: $(wc -l < "$W/ex/markers.csv") / $(wc -l < "$W/ex/plates.csv") (expected 340 / 3400 + header)"
h=$(head -1 "$W/ex/plates.csv"); [ "$h" = "time,plate1_Fx,plate1_Fy,plate1_Fz,plate1_COPx,plate1_COPy,plate1_COPz,plate1_Tz,plate2_Fx,plate2_Fy,plate2_Fz,plate2_COPx,plate2_COPy,plate2_COPz,plate2_Tz" ] && ok || bad "plates.csv header: $h"
pk=$(awk -F, 'NR>1 && $11>m {m=$11} END{printf "%.1f", m}' "$W/ex/plates.csv"); near "$pk" 839.7 0.06 && ok || bad "plates.csv plate2_Fz peak $pk N (inspect: 839.7 N)"
awk -F, 'NR==2 {exit !($12=="" && $15=="")}' "$W/ex/plates.csv" && ok || bad "plates.csv: unloaded plate 2 at the first sample has a COP: $(sed -n 2p "$W/ex/plates.csv")"
awk -F, 'NR>1 && $1+0>4.3 && $1+0<4.31 {if ($12=="" || $12<0.5 || $12>1.1) bad=1; n++} END{exit !(n>0 && !bad)}' "$W/ex/plates.csv" && ok || bad "plates.csv: plate 2 COP x not on plate 2 (0.51-1.02 m) in mid-stance"
# A truncated export (the first 150 kB: the header still promises 340 frames): read to its end with a
# warning, refused with --strict.
head -c 150000 "$Q" > "$W/trunc.c3d"
out=$("$G" inspect "$W/trunc.c3d" 2>&1); grep -q "declare 340 frames" <<<"$out" && grep -q "truncated file" <<<"$out" && ok || bad "truncated C3D: $out"
expect_error trunc_strict "strict reading refuses a truncated file" "$G" inspect "$W/trunc.c3d" --strict
# trial.format c3d: configs/qualisys.yaml runs as is; its errors name the key and list the file's labels.
"$G" inspect "$SRC/configs/qualisys.yaml" --out "$W/q.yaml" > "$W/q.txt" 2>&1 || bad "inspect qualisys: $(cat "$W/q.txt")"
r=$(awk '/^stance:/{f=1} f&&/^  right:/{getline; gsub(/[][,-]/," "); print $1, $2; exit}' "$W/q.yaml")
grep -q "lab frame: model x = lab +x (the pelvis markers' travel" "$W/q.txt" && grep -q "model y = lab +z (the plates' normal)" "$W/q.txt" && ok || bad "qualisys lab frame: $(grep 'lab frame' "$W/q.txt")"
expect_error c3d_role "trial.markers.heel_r: marker 'R_HEEL' is not in" "$G" inspect "$SRC/configs/qualisys.yaml" --set trial.markers.heel_r=R_HEEL
expect_error c3d_labels "(the file has: L_IAS, L_IPS" "$G" inspect "$SRC/configs/qualisys.yaml" --set trial.markers.heel_r=R_HEEL
out=$("$G" inspect "$SRC/configs/qualisys.yaml" --set trial.subject.mass=90 --set 'trial.standing=[4.06, 4.53]' 2>&1)
grep -q "trial.subject.mass 90 kg disagrees with the quiet-standing force by 34.9 %" <<<"$out" && ok || bad "mass against the standing force: no warning: $(grep -i warn <<<"$out")"
out=$("$G" inspect "$SRC/configs/qualisys.yaml" --set 'trial.plates={r: [1], l: [2]}' 2>&1)
grep -q "trial.plates gives plate 1 (3.595-4.152 s) to the right foot, but its COP lies 0.421 m" <<<"$out" && ok || bad "swapped plates: no warning"
# The fit: ankle RMSE 2.44 deg, vertical GRF 14.9 % BW (seed 1; bounds hold some slack).
"$G" fit "$SRC/configs/qualisys.yaml" --out "$W/qf" --quiet --threads 2 > "$W/qf.txt" 2>&1 || bad "fit qualisys: $(tail -5 "$W/qf.txt")"
rm=$(awk '/^rmse_deg:/{print $2; exit}' "$W/qf/fit.yaml"); vb=$(awk '/^      vertical:/{v=1} v&&/rmse_bw:/{print $2; exit}' "$W/qf/fit.yaml")
awk -v r="${rm:-99}" -v v="${vb:-99}" 'BEGIN{exit !(r<=3.0 && v<=0.25)}' && ok || bad "qualisys fit: ankle RMSE '$rm' deg, vertical GRF '$vb' BW (expected <= 3.0, <= 0.25)"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]

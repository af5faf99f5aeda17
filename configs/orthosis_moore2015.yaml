# SYNTHETIC orthosis strides from a REAL barefoot trial (the source's recipe, thesis 4.4.2): five right
# stances of Moore et al. 2015 (treadmill, 100 Hz; read in place from $GAITID_DATA_DIR), their measured
# driven kinematics and measured right ankle moment, moment x alpha plus an AFO spring k on the right
# ankle, contact and metatarsal values at the barefoot fit of configs/moore2015.yaml (strides 2-4,
# seed 1: RMSE 2.92 deg), 0.3 deg noise on the ankle angle. No public AFO trial exists: this is a study
# configuration for recovery over several strides fitted together (one stance of subject01 at 60 Hz
# leaves k a standard error of ~20 % at k = 50):
#   build/tools/study/gaitid_coverage --config configs/orthosis_moore2015.yaml --real-trial --seeds 5
#   gaitid simulate configs/orthosis_moore2015.yaml --out out/orthosis_moore.csv   (one CSV per stride: _0 ... _4)
#   gaitid fit configs/orthosis_moore2015_fit.yaml --out out/fit_orthosis_moore
# Files derived from the shared data stay outside the repository (out/ is ignored).
trial:
  format: moore2015
  name: moore2015_s15
  files:
    data: ${data}/moore2015_s15/UnpertPre_data.csv
    events: ${data}/moore2015_s15/UnpertPre_event.csv
  subject: {mass: 79.4, height: 1.832}     # SubjectInfo.csv; no markers: lengths from the height
  stance_side: r
  strides: [2, 3, 4, 5, 6]   # five right stances (indices of the complete stance windows; 0 = first)
  pad_s: 0.3
  belt_speed: {column: RightBeltSpeed, sign: -1}   # the file's speed is positive; the model's belt runs along -x
  pelvis_reference: com  # no pelvis data: the hip follows the measured whole-body centre of mass
  pelvis_tilt: double_support  # Moore's hip angles are against a pelvis whose tilt is not given: the constant tilt that lets both feet touch in double support
  foot_flat: mid_stance  # Moore's ankle zero (its own foot line, "about -90 deg") calibrated: the sole lies flat at mid-stance
  pelvis_height: stance_foot  # ...but its height is where each loaded foot's lowest sphere touches the floor (the COM offset
                               # of anthropometric geometry put the feet 2-6 cm into the floor at push-off)
  columns:
    pelvis_tx:  {column: COM_x, unit: m}
    pelvis_ty:  {column: COM_y, unit: m}
    pelvis_rot: {constant: 0}
    lumbar:     {constant: 0}
    hip_r:      {column: RightHipFlexionAngle, sign: 1, offset_deg: 0, unit: rad}
    knee_r:     {column: RightKneeFlexionAngle, sign: -1, offset_deg: 0, unit: rad}      # Moore: flexion +
    ankle_r:    {column: RightAnklePlantarFlexionAngle, sign: -1, offset_deg: -90, unit: rad}  # plantarflexion +, foot at -90 deg
    mtp_r:      {from: floor}   # no toe markers: the toe extension that keeps the toe sphere out of the floor (kinematic)
    hip_l:      {column: LeftHipFlexionAngle, sign: 1, offset_deg: 0, unit: rad}
    knee_l:     {column: LeftKneeFlexionAngle, sign: -1, offset_deg: 0, unit: rad}
    ankle_l:    {column: LeftAnklePlantarFlexionAngle, sign: -1, offset_deg: -90, unit: rad}
    mtp_l:      {from: floor}
  # Moore's moments are + plantarflexing; the trial's ankle moment is + dorsiflexing.
  moments: {r: {column: RightAnklePlantarFlexionMoment, sign: -1}, l: {column: LeftAnklePlantarFlexionMoment, sign: -1}}
  grf: {r: {column: RightGRF_y}, l: {column: LeftGRF_y}}
  foot: {from: anthropometric}
model:
  free: [ankle_*, mtp_r, mtp_l]
  law: source
  contact:   # barefoot fit of configs/moore2015.yaml (strides 2-4, seed 1): RMSE 2.92 deg
    heel:     {cN: 2.492e6, e: 0.4053, cT: 1.0e6, eT: 0.01, mu_st: 0.5, mu_sl: 0.4}
    forefoot: {cN: 1.254e7, e: 0.3093, cT: 2.0e6, eT: 0.1, mu_st: 0.9, mu_sl: 0.8}
  metatarsal: {k: 319.5}
  ground_offset: 0.000856
  afo: {worn: true, k: 50, c: 0, theta0: 0}
  alpha: 1.0
  output_dt: 0.01
  integrator: {rtol: 1.0e-5, atol: 1.0e-4}
synthetic:
  base: trial
  truth:
    afo.k: 50
    alpha: 0.85
  noise_deg: 0.3
  seed: 1

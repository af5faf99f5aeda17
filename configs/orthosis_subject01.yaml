# SYNTHETIC orthosis trial from a REAL barefoot trial (the source's recipe, thesis 4.4.2): subject01's
# measured driven kinematics and measured right ankle moment (read in place from $GAITID_DATA_DIR),
# moment x alpha plus an AFO spring k on the right ankle, contact and metatarsal values at the
# barefoot fit (gaitid fit configs/subject01.yaml, pelvis driven), 0.3 deg noise on the ankle angle.
# No public AFO trial exists: the trial this writes is labelled SYNTHETIC in its provenance.
# The window start moves onto the next sample (0.618 -> 0.6333 s) and the truth is simulated to its fixed point
# (identify::measured_truth_base); the fit config compares at the 60 Hz samples (model.output_dt = 1/60 s).
#   gaitid simulate configs/orthosis_subject01.yaml --out out/synthetic_orthosis_subject01.csv [--seed N] \
#          [--set synthetic.truth.afo.k=80 --set synthetic.truth.alpha=0.7]
#   gaitid fit configs/orthosis_subject01_fit.yaml --out out/fit_orthosis_subject01
# The synthetic CSV is derived from the shared data: keep it outside the repository (out/ is ignored).
trial:
  format: opensim
  name: subject01_right_stance   # the written trial is named subject01_right_stance_synthetic_orthosis
  files:
    coordinates: ${data}/opensim_subject01/subject01_walk_IK.mot
    moments: ${data}/opensim_subject01/subject01_walk_ID.sto
    grf: ${data}/opensim_subject01/subject01_walk_grf.mot
    markers: ${data}/opensim_subject01/subject01_walk.trc
    model: ${data}/opensim_subject01/subject01.osim   # hip joint in the pelvis frame, femur and tibia lengths
  subject: {mass: 72.6, height: 1.803}
  stance_side: r
  stance: 0              # the first complete right stance found from the vertical force (about 0.618-1.410 s)
  pad_s: all             # keep the whole 2.5 s recording (the left stance is replayed too)
  belt_speed: auto       # from the right heel marker's horizontal velocity in mid-stance (about -1.13 m/s)
  floor_y: -0.0075       # the force plates' surface: the COP height in subject01_walk_grf.mot
  pelvis_reference: origin   # IK pelvis_tx/ty are the OpenSim pelvis origin; the hip centre comes from files.model
  # model coordinate = sign * value + offset; OpenSim and the model share x forward, y up, rotations
  # counter-clockwise about +z: ankle + = dorsiflexion, knee - = flexion, hip + = flexion.
  columns:
    pelvis_tx:  {column: pelvis_tx, unit: m}
    pelvis_ty:  {column: pelvis_ty, unit: m}
    pelvis_rot: {column: pelvis_tilt, sign: 1, offset_deg: 0, unit: deg}
    lumbar:     {column: lumbar_extension, sign: 1, offset_deg: 0, unit: deg}
    hip_r:      {column: hip_flexion_r, sign: 1, offset_deg: 0, unit: deg}
    knee_r:     {column: knee_angle_r, sign: 1, offset_deg: 0, unit: deg}
    ankle_r:    {column: ankle_angle_r, sign: 1, offset_deg: 0, unit: deg}
    mtp_r:      {from: markers}    # the model file welds the toes: the metatarsal -> toe-tip marker line in the foot frame
    hip_l:      {column: hip_flexion_l, sign: 1, offset_deg: 0, unit: deg}
    knee_l:     {column: knee_angle_l, sign: 1, offset_deg: 0, unit: deg}
    ankle_l:    {column: ankle_angle_l, sign: 1, offset_deg: 0, unit: deg}
    mtp_l:      {from: markers}
  # ID generalized force of the ankle coordinate: the net moment on the foot, + dorsiflexing.
  moments: {r: {column: ankle_angle_r_moment, sign: 1}, l: {column: ankle_angle_l_moment, sign: 1}}
  grf: {r: {column: ground_force_vy}, l: {column: 1_ground_force_vy}}
  # metatarsal heads: the mean of the lateral and medial toe markers (a label may join markers with +)
  markers: {heel_r: R.Heel, met_r: R.Toe.Lat+R.Toe.Med, toe_r: R.Toe.Tip, heel_l: L.Heel, met_l: L.Toe.Lat+L.Toe.Med, toe_l: L.Toe.Tip}
  foot: {from: markers}
  events: {on_threshold: 20, off_threshold: 20}   # the dataset README's rule: loaded while > 20 N
model:
  free: [ankle_*, mtp_r, mtp_l]   # pelvis driven, as in the barefoot fit whose values are used
  law: source
  contact:   # barefoot fit of configs/subject01.yaml (seed 1): RMSE 1.70 deg
    heel:     {cN: 1.244e6, e: 0.1667, cT: 1.0e6, eT: 0.01, mu_st: 0.5, mu_sl: 0.4}
    forefoot: {cN: 1.678e6, e: 0.6498, cT: 2.0e6, eT: 0.1, mu_st: 0.9, mu_sl: 0.8}
  metatarsal: {k: 38.69}
  ground_offset: 0.006275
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

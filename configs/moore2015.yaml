# Barefoot fit to REAL data: right stances of Moore, Hnat & van den Bogert (2015), subject 15,
# unperturbed treadmill walking (~0.8 m/s), read in place from $GAITID_DATA_DIR. Fit on strides
# 2-4; validate on others with --set trial.strides=[5,6,7].
#   gaitid inspect configs/moore2015.yaml
#   gaitid fit configs/moore2015.yaml --out fit_moore
trial:
  format: moore2015
  name: moore2015_s15
  files:
    data: ${data}/moore2015_s15/UnpertPre_data.csv
    events: ${data}/moore2015_s15/UnpertPre_event.csv
  subject: {mass: 79.4, height: 1.832}     # SubjectInfo.csv; no markers: lengths from the height
  stance_side: r
  strides: [2, 3, 4]     # indices of the complete right stance windows of the event file (0 = first)
  pad_s: 0.3
  belt_speed: {column: RightBeltSpeed, sign: -1}   # the file's speed is positive; the model's belt runs along -x
  pelvis_reference: com  # no pelvis data: the hip follows the measured whole-body centre of mass
  pelvis_tilt: double_support  # Moore's hip angles are against a pelvis whose tilt is not given: the constant tilt that lets both feet touch in double support
  foot_flat: mid_stance  # Moore's ankle zero (its own foot line, "about -90 deg") calibrated: the sole lies flat at mid-stance
  pelvis_height: stance_side  # ...but its height is where the loaded foot's lowest sphere touches the floor (the COM offset
                               # of anthropometric geometry put the feet 2-6 cm into the floor at push-off); inside the right
                               # stance windows the right foot alone sets it (stance_foot's blend of both feet left the right
                               # heel up to 2 cm in the floor in double support: RMSE 2.86 deg against 1.90 with the same parameters)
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
  # The contact carries the body (issue 12). With the pelvis driven, the vertical force was set by how
  # far the measured kinematic chain pushed the spheres into the floor (RMSE 109-138 % of body weight on
  # strides 2-4). Here the pelvis translates freely, so the stance foot carries what the body's dynamics
  # ask of it; the left foot acts through its measured GRF (other_foot: measured), so the load shares in
  # double support are the measured ones; the pelvis rotation, trunk, hips, knees and the left leg stay
  # driven. Heel strike is the contact onset (initial_height: stance_contact). Friction is regularized
  # Coulomb (Simbody's and OpenSim's law): the source's elastic stick oscillates undamped with the body's
  # mass on it.
  free: [pelvis_tx, pelvis_ty, ankle_*, mtp_r]
  other_foot: measured
  initial_height: stance_contact
  law: source
  contact:
    heel:     {cN: 6.5e5, e: 0.4, mu_st: 0.5, mu_sl: 0.4, friction: regularized}
    forefoot: {cN: 1.0e7, e: 0.2, mu_st: 0.9, mu_sl: 0.8, friction: regularized}
  metatarsal: {k: 300}
  alpha: 1.0
  output_dt: 0.01
  integrator: {rtol: 1.0e-5, atol: 1.0e-4}
# Fitted to what the lab measured: the stance ankle angle and the stance foot's vertical and fore-aft
# GRF, each channel's noise variance unknown and estimated with the fit (maximum likelihood): no hand
# weight says how many degrees a newton is worth. The sigmas below are only where the search starts.
objective:
  ankle: {sigma_deg: 1.0}
  grf_y: {sigma_bw: 0.10}
  grf_x: {sigma_bw: 0.05}
  weighting: likelihood
parameters:
  contact.heel.cN:     {initial: 1.0e6, lower: 1.0e5, upper: 1.0e8, log: true}
  contact.forefoot.cN: {initial: 1.0e7, lower: 3.0e4, upper: 1.0e8, log: true}
  contact.heel.e:      {initial: 0.4, lower: 0.1, upper: 0.9}
  contact.forefoot.e:  {initial: 0.3, lower: 0.1, upper: 0.9}
  metatarsal.k:        {initial: 300, lower: 1, upper: 3000, log: true}
  # No foot markers: the heel and metatarsal spheres come from anthropometric ratios of the height, a few
  # cm uncertain (and the subject walks in shoes). Their positions along the sole are fitted (m, + forward).
  foot.heel.dx:        {initial: 0.0, lower: -0.03, upper: 0.03}
  foot.metatarsal.dx:  {initial: 0.0, lower: -0.04, upper: 0.06}
  # The lab's ankle moment against the kinematics (s, + the moment acts later): issue 13 found it leads.
  moment_delay:        {initial: 0.0, lower: -0.06, upper: 0.06}
  # Moore gives no pelvis tilt: its hip angles are against a pelvis held at the constant tilt of trial.pelvis_tilt,
  # so every thigh is off by the tilt's change over stance, and with the foot flat on the belt each degree of
  # leg error is about 100 N of fore-aft force. A smooth tilt correction over the stance window (rad: offset,
  # sin(pi s) and sin(2 pi s) terms), shared by the strides: fitted 2.97 -> 1.65 deg, held-out strides 5-7
  # 2.74-3.12 -> 2.03-2.64 deg, vertical GRF 11.8-15.7 -> 10.3-12.4 % BW (issue 12).
  kinematics.pelvis_rot.c0: {initial: 0.0, lower: -0.1, upper: 0.1}
  kinematics.pelvis_rot.c1: {initial: 0.0, lower: -0.1, upper: 0.1}
  kinematics.pelvis_rot.c2: {initial: 0.0, lower: -0.1, upper: 0.1}
  # The heel-strike ankle angle from the data (one sample after a fast swing) is a nuisance.
  initial.ankle:       {initial: 0.0, lower: -0.1, upper: 0.1}
search:
  global: lhs
  local: lm
  starts: 16
  max_evals: 900
  local_max_evals: 120
  seed: 1
  threads: 0

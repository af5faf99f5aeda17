# Barefoot fit to REAL data: the right stance of OpenSim's subject01 (treadmill walking), read in
# place from $GAITID_DATA_DIR (default ../shared/datasets; see its README). Nothing is copied.
#   gaitid inspect configs/subject01.yaml     # trial summary and kinematic replay
#   gaitid fit configs/subject01.yaml --out fit_subject01
trial:
  format: opensim
  name: subject01_right_stance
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
  # The contact carries the body (issue 12): the pelvis translates freely, the left foot acts through its
  # measured GRF, heel strike is the contact onset, regularized Coulomb friction (see configs/moore2015.yaml).
  # With the pelvis driven the vertical GRF was off by 47 % of body weight (r 0.23).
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
objective:            # ankle angle and the stance foot's GRF, channel variances estimated (maximum likelihood)
  ankle: {sigma_deg: 1.0}
  grf_y: {sigma_bw: 0.10}
  grf_x: {sigma_bw: 0.05}
  weighting: likelihood
parameters:
  contact.heel.cN:     {initial: 1.0e6, lower: 1.0e5, upper: 1.0e8, log: true}
  contact.forefoot.cN: {initial: 1.0e7, lower: 3.0e4, upper: 1.0e9, log: true}
  contact.heel.e:      {initial: 0.4, lower: 0.1, upper: 0.9}
  contact.forefoot.e:  {initial: 0.3, lower: 0.1, upper: 0.9}
  metatarsal.k:        {initial: 300, lower: 10, upper: 3000, log: true}
  # The heel sphere sits at the heel marker (the back of the calcaneus, 7 cm behind the ankle); the heel
  # pad that carries the body in loading response lies forward of it: its position along the sole is fitted.
  foot.heel.dx:        {initial: 0.0, lower: -0.03, upper: 0.05}
  foot.metatarsal.dx:  {initial: 0.0, lower: -0.04, upper: 0.04}
  initial.ankle:       {initial: 0.0, lower: -0.1, upper: 0.1}
  initial.ankle_velocity: {initial: 0.0, lower: -3, upper: 3}

search:
  global: lhs
  local: lm
  starts: 16
  max_evals: 900
  local_max_evals: 120
  seed: 1
  threads: 0

# A planar right-leg treadmill trial from GaitAnalysisToolKit (gatk_2d/rawdata.txt: markers and
# force plate 2 at 100 Hz, 7-10 s), read in place from $GAITID_DATA_DIR (default ../shared/datasets).
# Nothing is copied. The file has no joint angles and no joint moments:
#   - angles from the markers with the source's definitions (eqs. 4.1-4.6, tools/lab: gaitid/lab/markers.hpp),
#     smoothed at 6 Hz (the toolkit's own cutoff);
#   - the right ankle moment from gaitid's own planar inverse dynamics with FP2
#     (gaitid/lab/inverse_dynamics.hpp; gaitid_compare_id checks it against the toolkit's refresults.mat);
#   - stance from FP2's vertical force (the dataset README: right stance 7.21-7.99 s and 8.41-9.18 s).
#   gaitid inspect configs/gatk2d.yaml
trial:
  format: gatk2d
  name: gatk2d_right_stance
  files:
    data: ${data}/gatk_2d/rawdata.txt
  subject: {mass: 67.2}  # the dataset README; no stature given: estimated from the thigh and shank markers (Winter's ratios)
  stance_side: r
  stance: 0              # the first complete right stance (about 7.21-7.99 s)
  pad_s: all             # keep the whole 3 s
  belt_speed: auto       # from the heel marker's velocity in mid-stance (the README: about 0.98 m/s)
  floor_y: 0             # lab y = 0 is the plate surface (FP2.MomZ is about the lab origin: COP x = MomZ / ForY)
  max_gap_s: 0.1         # the file's NaN marker gaps near 7.38-7.57 s bridge at most 0.05 s: filled linearly and reported
  markers: {hip_r: RGTRO, knee_r: RLEK, ankle_r: RLM, heel_r: RHEE, met_r: RMT5, shoulders: RSHO}
  columns:
    pelvis_tx:  {from: markers}     # the hip marker (greater trochanter)
    pelvis_ty:  {from: markers}
    pelvis_rot: {constant: 0}       # the source drives the pelvis rotation as "always null"
    lumbar:     {from: markers}     # hip -> shoulder marker line (eqs. 4.5-4.6)
    hip_r:      {from: markers}     # eq. 4.1
    knee_r:     {from: markers}     # eq. 4.2
    ankle_r:    {from: markers}     # eq. 4.3 (heel -> metatarsal line against the shank)
    mtp_r:      {from: floor}       # no toe-tip marker: the toe extension that keeps the toe sphere out of the floor (kinematic)
    hip_l:      {constant: 0}       # no left-leg markers: held, the knee bent so that the left foot stays off the floor
    knee_l:     {constant: -60}     # deg
    ankle_l:    {constant: 0}
    mtp_l:      {constant: 0}
  moments: {r: {from: inverse_dynamics}}
  grf: {r: {column: FP2.ForY}}      # FP2.ForX and FP2.MomZ are read beside it
  events: {on_threshold: 20, off_threshold: 10}
model:
  free: [ankle_r, mtp_r]
  law: source
  contact:
    heel:     {cN: 6.5e5, e: 0.4, cT: 1.0e6, eT: 0.01, mu_st: 0.5, mu_sl: 0.4}
    forefoot: {cN: 1.0e7, e: 0.2, cT: 2.0e6, eT: 0.1, mu_st: 0.9, mu_sl: 0.8}
  metatarsal: {k: 300}
  alpha: 1.0
  output_dt: 0.01
  integrator: {rtol: 1.0e-5, atol: 1.0e-4}
parameters:
  contact.heel.cN:     {initial: 1.0e6, lower: 1.0e5, upper: 1.0e8, log: true}
  contact.forefoot.cN: {initial: 1.0e7, lower: 3.0e5, upper: 1.0e9, log: true}
  contact.heel.e:      {initial: 0.4, lower: 0.1, upper: 0.9}
  contact.forefoot.e:  {initial: 0.3, lower: 0.1, upper: 0.9}
  ground_offset:       {initial: 0.0, lower: -0.03, upper: 0.03}
search:
  global: lhs
  local: bobyqa
  starts: 8
  max_evals: 600
  local_max_evals: 120
  seed: 1
  threads: 0

# A lab's own C3D, end to end: Qualisys.c3d (pyomeca/ezc3d-testFiles, GPL-3.0; read in place from
# $GAITID_DATA_DIR, default ../shared/datasets, nothing copied). Overground walking at about 1.46 m/s,
# 55 markers (mm) at 200 Hz, two type-2 force plates at 2000 Hz: the left foot on plate 1, the right
# foot on plate 2. The file has no joint angles and no joint moments:
#   - the lab frame is mapped onto the model's plane: forward from the pelvis (trochanter) markers'
#     travel, up from the plates' normal, the floor at the plates' surface (gaitid inspect prints it);
#   - angles from the markers (eqs. 4.1-4.6, gaitid/lab/markers.hpp), segment lengths and foot spheres
#     from the markers, smoothed at 6 Hz;
#   - the right ankle moment from gaitid's planar inverse dynamics with the plate under the right foot
#     (each plate contact goes to the foot whose heel-metatarsal line lies nearest its COP);
#   - the right stance on plate 2 (about 4.06-4.64 s; the file's EVENT group: RHS 4.050, RTO 4.650).
#   gaitid inspect configs/qualisys.yaml && gaitid fit configs/qualisys.yaml
# Measured (seed 1): ankle RMSE 2.44 deg, vertical GRF RMSE 14.9 % BW (r 0.90), fore-aft 19.5 % BW; with the
# pelvis driven and the angle alone in the objective the ankle RMSE was 0.88 deg but the vertical GRF 126 % BW.
# Toe off: measured 4.643 s (plate 2 unloaded), the simulated foot is still loaded at the window's end (the
# fitted spheres penetrate 15-51 mm: the contact does not yet behave like a foot on a floor here).
# The lines a lab changes for its own file are marked "# lab:" (README, "A lab's own C3D").
trial:
  format: c3d
  name: qualisys_right_stance
  files:
    c3d: ${data}/c3d/Qualisys.c3d                     # lab: the file
  subject: {mass: 67}                                 # lab: kg. Not in the file: the mean vertical force of both plates over RHS-LHS (4.05-4.535 s, both feet on the plates) is 656 N = 66.9 kg; height from the leg markers
  stance_side: r                                      # lab
  stance: 0                                           # lab: the first complete right stance on a plate
  pad_s: all                                          # the recording is 1.7 s: keep it all
  lab_frame: {forward: auto, up: auto}                # lab: or +x / -y ... where auto cannot tell
  plates: auto                                        # lab: or {r: [2], l: [1]}
  smoothing_hz: 6
  markers:                                            # lab: the file's labels; a+b is the mean of a and b
    hip_r: R_FTC                                      # greater trochanter
    knee_r: R_FLE+R_FME                               # femoral epicondyles
    ankle_r: R_FAL+R_TAM                              # malleoli
    heel_r: R_FCC                                     # calcaneus
    met_r: R_FM1+R_FM5                                # first and fifth metatarsal heads
    hip_l: L_FTC
    knee_l: L_FLE+L_FME
    ankle_l: L_FAL+L_TAM
    heel_l: L_FCC
    met_l: L_FM1+L_FM5
    shoulders: L_SAJ+R_SAJ                            # acromia
  columns:
    mtp_r: {from: floor}                              # no toe-tip marker: the toe extension that keeps the toe sphere out of the floor
    mtp_l: {constant: 0}
  events: {on_threshold: 20, off_threshold: 10}
model:
  # The contact carries the body (as configs/subject01.yaml): the pelvis translates freely, the left foot
  # acts through its measured GRF (plate 1 until 4.152 s), heel strike is the contact onset, regularized friction.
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
  foot.heel.dx:        {initial: 0.0, lower: -0.03, upper: 0.05}
  foot.metatarsal.dx:  {initial: 0.0, lower: -0.04, upper: 0.04}
  initial.ankle:       {initial: 0.0, lower: -0.1, upper: 0.1}
  initial.ankle_velocity: {initial: 0.0, lower: -3, upper: 3}
search:
  global: lhs
  local: lm
  starts: 16
  max_evals: 900
  seed: 1
  threads: 0

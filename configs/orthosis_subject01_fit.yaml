# Orthosis fit (k, alpha) on the SYNTHETIC orthosis trial that configs/orthosis_subject01.yaml writes
# from subject01's real barefoot trial; contact and metatarsal parameters at the barefoot fit.
#   gaitid simulate configs/orthosis_subject01.yaml --out out/synthetic_orthosis_subject01.csv
#   gaitid fit configs/orthosis_subject01_fit.yaml --out out/fit_orthosis_subject01
#   (another file: --set trial.file=PATH)
trial:
  format: gaitid_csv
  name: subject01_right_stance_synthetic_orthosis
  file: ../out/synthetic_orthosis_subject01.csv
  stance_side: r
model:
  free: [ankle_*, mtp_r, mtp_l]   # pelvis driven, as in the barefoot fit whose values are used
  law: source
  contact:   # barefoot fit of configs/subject01.yaml (seed 1): RMSE 1.70 deg
    heel:     {cN: 1.244e6, e: 0.1667, cT: 1.0e6, eT: 0.01, mu_st: 0.5, mu_sl: 0.4}
    forefoot: {cN: 1.678e6, e: 0.6498, cT: 2.0e6, eT: 0.1, mu_st: 0.9, mu_sl: 0.8}
  metatarsal: {k: 38.69}
  ground_offset: 0.006275
  afo: {worn: true, k: 20, c: 0, theta0: 0}
  alpha: 1.0
  output_dt: 0.016666666666666666   # compare at the trial's own 60 Hz samples (the simulated stance starts on one); 0.01 s between them leaves 0.24 deg of spline error alone
  integrator: {rtol: 1.0e-5, atol: 1.0e-4}
parameters:
  afo.k: {initial: 20, lower: 1, upper: 300, log: true}
  alpha: {initial: 1.0, lower: 0.4, upper: 1.2}
search:
  global: lhs
  local: lm
  starts: 8        # 8 starts, 3 polishes: on gaitid's pattern over 80 seeded fits k within 10 % 76/80, alpha within 0.03 56/80, both intervals cover 69/80
  max_evals: 240   # (4 starts / 120: 73, 52, 64 of 80; gaitid_coverage, noted on issue 4)
  local_max_evals: 60
  seed: 1

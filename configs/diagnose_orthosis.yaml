# Diagnosis of the synthetic orthosis trial: baseline fit of (afo.k, alpha), residual analysis, every
# catalogue extension refitted along its profile, verdict by Delta BIC (> 10) and a likelihood-ratio
# test. The trial is SYNTHETIC (gaitid's gait pattern; see datasets/README.md). To hide an effect:
#   gaitid simulate configs/diagnose_orthosis.yaml --out T.csv --set model.moment_delay=0.02
#   gaitid diagnose configs/diagnose_orthosis.yaml --set trial.file=T.csv --out DIR
trial:
  name: synthetic_orthosis
  file: ../datasets/synthetic_orthosis.csv
  stance_side: r
model:
  free: [ankle_*, mtp_r]
  law: source
  contact:
    heel:     {cN: 1.0e6, e: 0.4, cT: 1.0e6, eT: 0.01, mu_st: 0.5, mu_sl: 0.4}
    forefoot: {cN: 2.0e6, e: 0.2, cT: 2.0e6, eT: 0.1, mu_st: 0.9, mu_sl: 0.8}
  metatarsal: {k: 300}
  afo: {worn: true, k: 20, c: 0, theta0: 0}
  alpha: 1.0
  output_dt: 0.01
  end_trim: 0.03        # stop 30 ms before toe off: an unloading foot spun by the measured moment puts cliffs in the cost
  initial_window: 0.05  # initial ankle state from the last 50 ms of swing
  integrator: {rtol: 1.0e-6, atol: 1.0e-5}  # RMSEs a few thousandths of a degree apart are compared
parameters:
  afo.k: {initial: 20, lower: 1, upper: 300, log: true}
  alpha: {initial: 1.0, lower: 0.4, upper: 1.2}
  # The stance ankle's angle and rate at heel strike come from the noisy last 50 ms of swing; fitted as
  # nuisances (not headline parameters), so that no catalogue entry is named for absorbing that noise.
  # Null trials (gaitid_detection_limits --null --seeds 20 --seed0 2000): 3 of 20 named an effect without
  # these two, 0 of 20 with them.
  initial.ankle:          {initial: 0.0, lower: -0.05, upper: 0.05}
  initial.ankle_velocity: {initial: 0.0, lower: -1.0, upper: 1.0}
search:
  global: lhs
  local: lm
  starts: 4
  max_evals: 120
  local_max_evals: 60
  seed: 1
diagnose:
  min_delta_bic: 10     # a candidate must lower BIC by more than 10
  lrt_alpha: 0.01
  profile_points: 7
  iterations: 8         # Levenberg-Marquardt iterations per profile point
  # uncertainty: auto     # candidates' intervals and fixed-rule statistic: auto (ar1 on measured trials, white on synthetic), white or ar1
  # stride_check: auto    # refit the verdict's candidate with each stride left out: auto (on measured trials with 3+ strides), on or off
  # metatarsal_check: auto  # the stance toes against their measured angle, and a refit with them driven by it: auto or off
  # threshold: bootstrap  # calibrate the threshold by null trials simulated from the baseline fit (default: bic)
  # bootstrap: {trials: 400, seed: 1, false_alarm: 0.05}
  # rounds: 3             # include what the verdict names and diagnose again; DIR/extended.yaml
synthetic:
  pattern: {period: 1.1, stance_fraction: 0.62, belt_speed: -1.1, mass: 72.6, height: 1.80, load_fraction: 0.6}
  truth:
    afo.k: 50
    alpha: 0.85
  noise_deg: 0.3
  seed: 12

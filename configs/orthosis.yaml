# Orthosis fit: AFO stiffness k and muscle-moment scale alpha, contact and metatarsal parameters held
# at the barefoot values. The orthosis trial is SYNTHETIC (no public AFO trial exists): the source's
# recipe on gaitid's barefoot pattern, measured moment x alpha plus an AFO spring k, 0.3 deg noise.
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
parameters:
  afo.k: {initial: 20, lower: 1, upper: 300, log: true}
  alpha: {initial: 1.0, lower: 0.4, upper: 1.2}
  # Nuisance: offsets of the heel-strike state taken from the last swing samples, whose noise the whole
  # stance inherits (rad, rad/s). With them both intervals cover the truth in 74/80 seeded fits, not 67/80.
  initial.ankle:          {initial: 0.0, lower: -0.05, upper: 0.05}
  initial.ankle_velocity: {initial: 0.0, lower: -1.0, upper: 1.0}
search:
  global: lhs
  local: lm
  starts: 8        # Levenberg-Marquardt polishes in rounds: on gaitid's pattern over 80 seeded fits k within 10 % 76/80, alpha within 0.03 66/80,
  max_evals: 240   # both intervals cover 74/80, 1.9 s a fit (without the nuisance offsets 75, 59, 67; BOBYQA 76, 56, 69; an efficient estimator
                   # is expected to land alpha within 0.03 in about 60-64 of 80 (Cramer-Rao): gaitid_coverage --local lm [--nuisance], noted on issue 4)
  local_max_evals: 60
  seed: 1
report:
  profile_max_free: 4   # profile-likelihood intervals for all four (about 7 s more)
synthetic:
  pattern: {period: 1.1, stance_fraction: 0.62, belt_speed: -1.1, mass: 72.6, height: 1.80, load_fraction: 0.6}
  truth:
    afo.k: 50
    alpha: 0.85
  noise_deg: 0.3
  seed: 12

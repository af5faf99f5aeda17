# Orthosis fit (k, alpha) on the five SYNTHETIC orthosis strides that configs/orthosis_moore2015.yaml
# writes from Moore et al. 2015's real barefoot strides 2-6 (one k and alpha, all strides in one objective);
# contact and metatarsal parameters at the barefoot fit of configs/moore2015.yaml.
#   gaitid simulate configs/orthosis_moore2015.yaml --out out/orthosis_moore.csv   (writes _0 ... _4)
#   gaitid fit configs/orthosis_moore2015_fit.yaml --out out/fit_orthosis_moore
trial:
  format: gaitid_csv
  name: moore2015_s15_synthetic_orthosis
  files: [../out/orthosis_moore_0.csv, ../out/orthosis_moore_1.csv, ../out/orthosis_moore_2.csv,
          ../out/orthosis_moore_3.csv, ../out/orthosis_moore_4.csv]
  stance_side: r
model:
  free: [ankle_*, mtp_r, mtp_l]
  law: source
  contact:   # barefoot fit of configs/moore2015.yaml (strides 2-4, seed 1): RMSE 2.92 deg
    heel:     {cN: 2.492e6, e: 0.4053, cT: 1.0e6, eT: 0.01, mu_st: 0.5, mu_sl: 0.4}
    forefoot: {cN: 1.254e7, e: 0.3093, cT: 2.0e6, eT: 0.1, mu_st: 0.9, mu_sl: 0.8}
  metatarsal: {k: 319.5}
  ground_offset: 0.000856
  afo: {worn: true, k: 20, c: 0, theta0: 0}
  alpha: 1.0
  output_dt: 0.01   # the trial's own 100 Hz samples (each stride's window starts on one)
  integrator: {rtol: 1.0e-5, atol: 1.0e-4}
parameters:
  afo.k: {initial: 20, lower: 1, upper: 300, log: true}
  alpha: {initial: 1.0, lower: 0.4, upper: 1.2}
search:
  global: lhs
  local: lm
  starts: 16       # five strides, 4 (k, alpha) x 10 seeds (gaitid_coverage --real-trial --starts 16 --local lm): k within 10 % 35/40,
  max_evals: 240   # alpha within 0.03 32/40, both intervals cover 27/40 (BOBYQA, 8 starts: 33, 31, 22 of 40)
  local_max_evals: 60
  seed: 1

// gaitid_coverage: how often does an orthosis fit of (AFO k, alpha) recover the truth, and how often
// do its reported 95 % intervals cover it? For several known (k, alpha) and N noise seeds it builds
// synthetic orthosis trials with the source's recipe (barefoot driven kinematics and ankle moment,
// moment x alpha plus an AFO spring k on the stance ankle, Gaussian angle noise), fits (k, alpha)
// and counts; per case also the Cramer-Rao bound at the truth (the least scatter an unbiased estimator
// has with this data and noise, linearised) and the counts within the criteria that an efficient
// estimator is expected to reach. Not a ctest test (a study: minutes).
//
//   gaitid_coverage [--config configs/orthosis.yaml] [--seeds 20] [--noise-deg 0.3]
//                   [--cases 50:0.85,120:0.7,25:0.95,80:0.8] [--threads 2] [--set key=value ...]
//   gaitid_coverage --config configs/subject01.yaml --real-trial ...
//   gaitid_coverage --config configs/orthosis_moore2015.yaml --real-trial ...   (several strides: one joint fit)
//
// Default: the barefoot trial is gaitid's synthetic gait pattern (the config's synthetic.pattern,
// contact values from its model and synthetic.truth). --real-trial: the barefoot trial is the config's
// own trial (any format the trial loader reads, e.g. OpenSim subject01): its driven kinematics and
// measured ankle moment; the model (split, contact and metatarsal values) is the config's. A trial
// section with several stance windows (trial.strides) gives one orthosis trial per stride, each with
// its own noise, fitted together (one k and alpha, the residuals of all strides in one objective).
// The fit always frees afo.k (1..300, log, initial 20) and alpha (0.4..1.2, initial 1.0); the search
// defaults to LHS 8 starts, 240 evaluations, BOBYQA 60 (configs/orthosis.yaml before it moved to the
// Levenberg-Marquardt polish: pass --local lm for today's config), seeded per repeat; --starts,
// --local, --max-evals, --local-max-evals change it.
#include <CLI/CLI.hpp>
#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "config.hpp"
#include "gaitid/lab/trial_formats.hpp"
#include "gaitid/identify/fit.hpp"
#include "gaitid/identify/report.hpp"
#include "gaitid/identify/search.hpp"
#include "gaitid/identify/synthetic.hpp"

using namespace gaitid;

namespace {

struct Case {
  double k, alpha;
};

std::vector<Case> parse_cases(const std::string& s) {
  std::vector<Case> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no ':'");
      std::size_t used = 0;
      const double k = std::stod(item.substr(0, colon), &used);
      const double a = std::stod(item.substr(colon + 1));
      if (!(k > 0.0) || !(a > 0.0)) throw std::invalid_argument("not positive");
      out.push_back({k, a});
    } catch (const std::exception&) {
      throw CLI::ValidationError("--cases", "expected K:ALPHA pairs separated by commas (e.g. 50:0.85,120:0.7), found '" + item + "'");
    }
  }
  if (out.empty()) throw CLI::ValidationError("--cases", "no case given");
  return out;
}

// The orthosis trial's noise-free base for one truth. For gaitid's pattern: the pattern itself
// (synthesize_trial replaces the stance ankle and toes by the truth simulation). For a measured
// trial: identify::measured_truth_base (window start on a sample, truth repeated to its fixed point;
// `self_rmse_deg` is what is left), compared at the trial's own samples (output_dt = sample interval).
identify::Trial noise_free_base(const identify::Trial& barefoot, const identify::ModelOptions& truth, bool real,
                                double& self_rmse_deg) {
  self_rmse_deg = 0.0;
  if (!real) return barefoot;
  identify::MeasuredTruthBase b = identify::measured_truth_base(barefoot, truth);
  self_rmse_deg = b.self_rmse_deg;
  return std::move(b.trial);
}

/// Cramer-Rao bound at the truth: the Jacobian of the residuals (deg) with respect to k and alpha by
/// central differences (1 % of k, 0.005 of alpha) on the noise-free trials, cov = noise^2 (J^T J)^-1:
/// the least standard deviation an unbiased estimator has with this much data and noise, and from it
/// the expected fraction of repeats within the criteria (|k/k0 - 1| <= 0.10, |alpha - alpha0| <= 0.03)
/// for an efficient one. A local (linearised) figure: where the cost jumps at contact events within a
/// step it understates the scatter; and the noisy heel-strike state, which the noise-free trials lack,
/// adds scatter that only --nuisance models.
struct Bound {
  double sd_k = std::nan(""), sd_a = std::nan(""), best_k = std::nan(""), best_a = std::nan("");
};
Bound cramer_rao(const std::vector<identify::Trial>& start, const identify::ModelOptions& truth, const identify::ModelOptions& base,
                 const std::vector<identify::ParameterSpec>& specs, double noise, double k, double a) {
  std::vector<std::shared_ptr<const identify::StanceModel>> models;
  for (const auto& b : start)
    models.push_back(std::make_shared<identify::StanceModel>(identify::synthesize_trial(b, truth, 0.0, 1, "crb"), base));
  identify::Objective obj(models, identify::ParameterTransform(specs));
  // The truth: k, alpha, and 0 for the nuisance offsets of the initial state (which the noise-free
  // trial's own samples give exactly). Steps: 1 % of k, 0.005 of alpha, 0.002 rad, 0.05 rad/s.
  std::vector<double> x0(specs.size(), 0.0), h(specs.size(), 0.0);
  x0[0] = k, x0[1] = a, h[0] = 0.01 * k, h[1] = 0.005;
  for (std::size_t j = 2; j < specs.size(); ++j) h[j] = identify::split_trial_suffix(specs[j].name) == "initial.ankle" ? 0.002 : 0.05;
  Bound b;
  Eigen::MatrixXd J;
  for (std::size_t j = 0; j < specs.size(); ++j) {
    std::vector<double> xp = x0, xm = x0;
    xp[j] += h[j], xm[j] -= h[j];
    const identify::Evaluation ep = obj.evaluate_values(xp), em = obj.evaluate_values(xm);
    if (ep.failed || em.failed) return b;
    if (j == 0) J.resize(static_cast<Eigen::Index>(ep.residuals.size()), static_cast<Eigen::Index>(specs.size()));
    for (std::size_t i = 0; i < ep.residuals.size(); ++i)
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (ep.residuals[i] - em.residuals[i]) / (2 * h[j]);
  }
  const Eigen::MatrixXd F = J.transpose() * J;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(F);
  const auto& sv = svd.singularValues();
  if (!(sv(sv.size() - 1) > 1e-12 * sv(0))) return b;  // not identifiable at the truth: no bound
  const Eigen::MatrixXd cov = noise * noise * F.inverse();
  b.sd_k = std::sqrt(cov(0, 0));
  b.sd_a = std::sqrt(cov(1, 1));
  b.best_k = std::erf(0.10 * k / (b.sd_k * std::sqrt(2.0)));
  b.best_a = std::erf(0.03 / (b.sd_a * std::sqrt(2.0)));
  return b;
}

struct Tally {
  int n = 0, failed = 0, k_ok = 0, a_ok = 0, k_cov = 0, a_cov = 0, both_cov = 0, kp_cov = 0, ap_cov = 0, bothp_cov = 0;
  double sk = 0, skk = 0, sa = 0, saa = 0, srmse = 0, wall = 0;
  long evals = 0;
  /// Counts and totals of another case (the per-case sums of values are not needed overall).
  Tally& operator+=(const Tally& o) {
    n += o.n;
    failed += o.failed;
    k_ok += o.k_ok;
    a_ok += o.a_ok;
    k_cov += o.k_cov;
    a_cov += o.a_cov;
    both_cov += o.both_cov;
    kp_cov += o.kp_cov;
    ap_cov += o.ap_cov;
    bothp_cov += o.bothp_cov;
    evals += o.evals;
    wall += o.wall;
    return *this;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gaitid_coverage: recovery and interval coverage of orthosis (k, alpha) fits over seeded repeats"};
  std::string config = "configs/orthosis.yaml", cases_s = "50:0.85,120:0.7,25:0.95,80:0.8";
  int seeds = 20, threads = 2, starts = 8, max_evals = 240, local_max_evals = 60;
  std::string local = "bobyqa";
  bool verbose = false;
  double noise = 0.3;
  bool real = false, nuisance = false;
  std::vector<std::string> overrides;
  app.add_option("--config", config, "config: the model, and the barefoot trial (synthetic pattern or, with --real-trial, its trial section)");
  app.add_option("--seeds", seeds, "noise seeds per case")->check(CLI::PositiveNumber);
  app.add_flag("--nuisance", nuisance, "also fit initial.ankle and initial.ankle_velocity (nuisance offsets of the heel-strike state; one pair per stride, name@j)");
  app.add_option("--noise-deg", noise, "Gaussian noise on the ankle angle (deg)")->check(CLI::NonNegativeNumber);
  app.add_option("--cases", cases_s, "known (k N m/rad, alpha) pairs: K:A,K:A,...");
  app.add_option("--threads", threads, "search threads per fit")->check(CLI::PositiveNumber);
  app.add_option("--starts", starts, "search: LHS starts (configs/orthosis.yaml: 8)")->check(CLI::PositiveNumber);
  app.add_option("--max-evals", max_evals, "search: evaluation budget per fit (configs/orthosis.yaml: 240)")->check(CLI::PositiveNumber);
  app.add_option("--local-max-evals", local_max_evals, "search: budget per local polish (configs/orthosis.yaml: 60)")->check(CLI::PositiveNumber);
  app.add_option("--local", local, "search: local polish, bobyqa | sbplx | neldermead | lm (default bobyqa; configs/orthosis.yaml: lm)");
  app.add_flag("--verbose", verbose, "one line per fit on stderr");
  app.add_flag("--real-trial", real, "start from the config's own (measured barefoot) trial instead of the synthetic pattern");
  app.add_option("--set", overrides, "override a config value (dotted.key=value)");
  std::vector<Case> cases;
  try {
    app.parse(argc, argv);
    cases = parse_cases(cases_s);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const config::Config c = config::load_config(config, overrides);
    identify::ModelOptions base = c.model;
    for (const auto& [name, value] : c.truth)
      if (name.rfind("afo.", 0) != 0 && name != "alpha") identify::apply_parameter(base, name, value);
    base.afo = true;
    std::vector<identify::Trial> barefoot;
    if (real) {
      barefoot = lab::load_trials(c.trial_spec);
      if (barefoot.empty()) throw std::runtime_error(config + ": trial section yields no trial");
      for (const auto& b : barefoot) {
        if (b.orthosis) throw std::runtime_error(config + ": trial '" + b.name + "' is an orthosis trial; a barefoot trial is needed");
        if (b.time.size() < 2) throw std::runtime_error(config + ": trial '" + b.name + "' has fewer than two samples");
      }
      base.output_dt = barefoot.front().time[1] - barefoot.front().time[0];
    } else {
      identify::GaitPatternSpec sp = c.pattern;
      sp.heel = base.heel;
      sp.forefoot = base.forefoot;
      barefoot.push_back(identify::make_gait_pattern(sp));
    }
    std::vector<identify::ParameterSpec> specs{{"afo.k", 20, 1, 300, false, true}, {"alpha", 1.0, 0.4, 1.2, false, false}};
    if (nuisance) {  // the heel-strike state's offsets (the last swing sample carries noise): one pair per stride
      for (std::size_t j = 0; j < barefoot.size(); ++j) {
        const std::string at = barefoot.size() > 1 ? "@" + std::to_string(j) : "";
        specs.push_back({"initial.ankle" + at, 0.0, -0.05, 0.05, false, false});
        specs.push_back({"initial.ankle_velocity" + at, 0.0, -1.0, 1.0, false, false});
      }
    }
    std::printf("gaitid_coverage: %s, barefoot trial: %s (%s)%s\n", config.c_str(), barefoot.front().name.c_str(),
                real ? "the config's trial" : "gaitid's synthetic pattern",
                barefoot.size() > 1 ? (", " + std::to_string(barefoot.size()) + " strides fitted together").c_str() : "");
    std::printf("  split: free");
    for (const auto& f : base.free_coordinates) std::printf(" %s", f.c_str());
    std::printf("; heel cN %.3g e %.2f, forefoot cN %.3g e %.2f, metatarsal k %.1f; compared every %.4f s; stance",
                base.heel.cN, base.heel.e, base.forefoot.cN, base.forefoot.e, base.metatarsal_k, base.output_dt);
    for (const auto& b : barefoot) std::printf(" %.3f-%.3f s", b.stance_start, b.stance_end);
    std::printf("\n");
    std::printf("  search: LHS %d starts, %d evaluations, %s polish %d%s\n", starts, max_evals, local.c_str(), local_max_evals,
                nuisance ? "; initial.ankle and initial.ankle_velocity free (nuisance)" : "");
    std::printf("  %d seeds per case, noise %.2f deg, %d search thread(s); criteria: |k/k0 - 1| <= 0.10, |alpha - alpha0| <= 0.03\n\n",
                seeds, noise, threads);
    std::printf("%7s %6s | %4s %4s | %8s %8s | %8s %8s %8s | %8s %8s %8s | %9s %7s %7s %6s | %6s %6s | %7s %6s %6s %6s\n", "k", "alpha", "n",
                "fail", "k<=10%", "a<=0.03", "k CI", "a CI", "both CI", "k pCI", "a pCI", "both pCI", "k mean", "k sd", "a mean", "a sd",
                "RMSE", "s/fit", "CRB k", "CRB a", "best k", "best a");
    Tally all;
    double all_best_k = 0.0, all_best_a = 0.0;
    int all_bounded = 0;
    const auto t_start = std::chrono::steady_clock::now();
    for (std::size_t ci = 0; ci < cases.size(); ++ci) {
      const Case& cs = cases[ci];
      Tally t;
      identify::ModelOptions truth = base;
      truth.afo_k = cs.k;
      truth.alpha = cs.alpha;
      std::vector<identify::Trial> start;
      try {
        for (const auto& b : barefoot) {
          double self_rmse = 0.0;
          start.push_back(noise_free_base(b, truth, real, self_rmse));
          if (real)
            std::fprintf(stderr, "case k=%g alpha=%g, %s %.3f-%.3f s: noise-free truth reproduces its own trial to %.4f deg RMSE\n",
                         cs.k, cs.alpha, b.name.c_str(), b.stance_start, b.stance_end, self_rmse);
        }
      } catch (const std::runtime_error& e) {
        std::fprintf(stderr, "case k=%g alpha=%g: %s\n", cs.k, cs.alpha, e.what());
        t.n = t.failed = seeds;
      }
      for (int s = 1; s <= seeds && t.failed < seeds; ++s) {
        const unsigned seed = static_cast<unsigned>(1000 * (ci + 1) + s);
        ++t.n;
        identify::FitSetup setup;
        try {
          for (std::size_t j = 0; j < start.size(); ++j)
            setup.trials.push_back(
                identify::synthesize_trial(start[j], truth, noise, identify::stride_seed(seed, j), "gaitid_coverage"));
        } catch (const std::runtime_error& e) {
          ++t.failed;  // the truth simulation itself failed: no trial to fit
          std::fprintf(stderr, "case k=%g alpha=%g seed %u: %s\n", cs.k, cs.alpha, seed, e.what());
          continue;
        }
        setup.model = base;
        setup.parameters = specs;
        setup.search.starts = starts;
        setup.search.max_evals = max_evals;
        setup.search.local_max_evals = local_max_evals;
        setup.search.local = local;
        setup.search.seed = seed;
        setup.search.threads = threads;
        setup.report = c.report;
        setup.report.threads = threads;
        const identify::Fit fit(std::move(setup));  // the one fit pipeline (identify/fit.hpp)
        const auto t0 = std::chrono::steady_clock::now();
        const identify::FitReport rep = fit.run().report;
        t.wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        t.evals += rep.evaluations;
        const auto& pk = rep.parameters[0];
        const auto& pa = rep.parameters[1];
        const bool kc = pk.ci_lo <= cs.k && cs.k <= pk.ci_hi, ac = pa.ci_lo <= cs.alpha && cs.alpha <= pa.ci_hi;
        t.k_ok += std::abs(pk.value / cs.k - 1.0) <= 0.10;
        t.a_ok += std::abs(pa.value - cs.alpha) <= 0.03;
        t.k_cov += kc;
        t.a_cov += ac;
        t.both_cov += kc && ac;
        const bool kpc = pk.profiled && pk.profile_lo <= cs.k && cs.k <= pk.profile_hi;
        const bool apc = pa.profiled && pa.profile_lo <= cs.alpha && cs.alpha <= pa.profile_hi;
        t.kp_cov += kpc;
        t.ap_cov += apc;
        t.bothp_cov += kpc && apc;
        t.sk += pk.value;
        t.skk += pk.value * pk.value;
        t.sa += pa.value;
        t.saa += pa.value * pa.value;
        t.srmse += rep.cost_final;
        if (verbose)
          std::fprintf(stderr, "k0 %g alpha0 %g seed %u: k %.3f [%.3f, %.3f] profile [%.3f, %.3f] alpha %.4f [%.4f, %.4f] profile [%.4f, %.4f] RMSE %.3f, %ld evaluations, %s\n",
                       cs.k, cs.alpha, seed, pk.value, pk.ci_lo, pk.ci_hi, pk.profile_lo, pk.profile_hi, pa.value, pa.ci_lo, pa.ci_hi,
                       pa.profile_lo, pa.profile_hi, rep.cost_final, rep.evaluations, rep.termination.c_str());
      }
      const int m = t.n - t.failed;
      auto sd = [&](double s1, double s2) { return m > 1 ? std::sqrt(std::max(0.0, (s2 - s1 * s1 / m) / (m - 1))) : 0.0; };
      const Bound crb = start.empty() ? Bound{} : cramer_rao(start, truth, base, specs, noise, cs.k, cs.alpha);
      if (std::isfinite(crb.best_k)) all_best_k += crb.best_k * m, all_best_a += crb.best_a * m, all_bounded += m;
      std::printf("%7.1f %6.3f | %4d %4d | %3d/%-4d %3d/%-4d | %3d/%-4d %3d/%-4d %3d/%-4d | %3d/%-4d %3d/%-4d %3d/%-4d | %9.3f %7.3f %7.4f %6.4f | %6.3f %6.2f | %7.3f %6.4f %6.2f %6.2f\n",
                  cs.k, cs.alpha, t.n, t.failed, t.k_ok, m, t.a_ok, m, t.k_cov, m, t.a_cov, m, t.both_cov, m, t.kp_cov, m, t.ap_cov, m,
                  t.bothp_cov, m,
                  m ? t.sk / m : 0.0, sd(t.sk, t.skk), m ? t.sa / m : 0.0, sd(t.sa, t.saa), m ? t.srmse / m : 0.0,
                  m ? t.wall / m : 0.0, crb.sd_k, crb.sd_a, crb.best_k * m, crb.best_a * m);
      all += t;
    }
    const int m = all.n - all.failed;
    std::printf("\nall: %d fits (%d truth simulations failed); k within 10 %%: %d/%d; alpha within 0.03: %d/%d; "
                "95 %% intervals cover k: %d/%d, alpha: %d/%d, both: %d/%d; profile intervals cover k: %d/%d, alpha: %d/%d, both: %d/%d\n",
                m, all.failed, all.k_ok, m, all.a_ok, m, all.k_cov, m, all.a_cov, m, all.both_cov, m, all.kp_cov, m, all.ap_cov, m,
                all.bothp_cov, m);
    std::printf("Cramer-Rao bound at the truth (noise-free Jacobian): an efficient unbiased estimator is expected to land k within 10 %% "
                "in %.1f and alpha within 0.03 in %.1f of the %d fits whose case has a bound\n", all_best_k, all_best_a, all_bounded);
    std::printf("evaluations %ld, fitting wall time %.1f s, total %.1f s\n", all.evals, all.wall,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "gaitid_coverage: " << e.what() << "\n";
    return 1;
  }
}

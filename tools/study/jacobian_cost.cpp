// gaitid_jacobian_cost: what Levenberg-Marquardt's residual Jacobian costs and how close it is to the
// derivative, by forward differences (search.jacobian: differences) and by forward sensitivities
// (sensitivities), on a config's trials at its parameters' initial values (a fit's values with
// --set parameters.NAME.initial=V, or a diagnosis' DIR/extended.yaml).
//
// Each Jacobian is timed over --repeats runs (fastest kept; one thread). The reference is central
// differences of whole evaluations at a tight integrator tolerance (rtol 1e-8, atol 1e-9; step
// --ref-step on the unit box); per free parameter the relative distance |J_col - ref| / |ref| of each.
//   gaitid_jacobian_cost CONFIG [--set key=value]... [--repeats N] [--step H] [--ref-step H]
// --step: the differences' step on the unit box (LM's: 1e-3 in the diagnosis, 1e-2 to 1e-3 in the search).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "config.hpp"
#include "gaitid/identify/fit.hpp"
#include "gaitid/lab/trial_formats.hpp"

using namespace gaitid;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::MatrixXd differences(const identify::Objective& obj, const std::vector<double>& u, const std::vector<double>& r0, double h) {
  const int p = obj.transform().n_free();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(r0.size()), p);
  for (int k = 0; k < p; ++k) {
    std::vector<double> uk = u;
    const double hk = u[static_cast<std::size_t>(k)] + h <= 1.0 ? h : -h;
    uk[static_cast<std::size_t>(k)] += hk;
    const identify::Evaluation e = obj.evaluate_unit(uk);
    for (Eigen::Index i = 0; i < J.rows(); ++i) J(i, k) = (e.residuals[static_cast<std::size_t>(i)] - r0[static_cast<std::size_t>(i)]) / hk;
  }
  return J;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: gaitid_jacobian_cost CONFIG [--set key=value]... [--repeats N] [--step H] [--ref-step H]\n");
    return 2;
  }
  const std::string config_path = argv[1];
  std::vector<std::string> sets;
  int repeats = 3;
  double step = 1e-3, ref_step = 1e-4;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--set") && i + 1 < argc) sets.push_back(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--step") && i + 1 < argc) step = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--ref-step") && i + 1 < argc) ref_step = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "gaitid_jacobian_cost: unknown argument '%s'\n", argv[i]);
      return 2;
    }
  }
  try {
    const config::Config c = config::load_config(config_path, sets);
    const identify::FitSetup setup = config::fit_setup(c, lab::load_trials(c.trial_spec));
    const identify::Fit fit(setup);
    const identify::Objective& obj = fit.objective();
    const std::vector<double> u = obj.transform().initial_unit();
    const int p = obj.transform().n_free();
    double t_eval = 1e300, t_diff = 1e300, t_sens = 1e300;
    identify::Evaluation e0;
    Eigen::MatrixXd Jd, Js;
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      e0 = obj.evaluate_unit(u);
      t_eval = std::min(t_eval, seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      Jd = differences(obj, u, e0.residuals, step);
      t_diff = std::min(t_diff, seconds_since(t0));
      t0 = std::chrono::steady_clock::now();
      obj.evaluate_unit_jacobian(u, Js);
      t_sens = std::min(t_sens, seconds_since(t0));
    }
    if (e0.failed) throw std::runtime_error("the simulation at the initial values fails");
    // The reference: central differences at a tight tolerance.
    identify::FitSetup tight = setup;
    tight.model.integrator.rtol = 1e-8;
    tight.model.integrator.atol = 1e-9;
    tight.model.integrator.atol_tangential = 1e-11;
    tight.model.integrator.max_steps = 2000000;
    const identify::Fit tfit(tight);
    const identify::Objective& tobj = tfit.objective();
    Eigen::MatrixXd Jr(Jd.rows(), p);
    for (int k = 0; k < p; ++k) {
      std::vector<double> up = u, um = u;
      up[static_cast<std::size_t>(k)] = std::min(1.0, u[static_cast<std::size_t>(k)] + ref_step);
      um[static_cast<std::size_t>(k)] = std::max(0.0, u[static_cast<std::size_t>(k)] - ref_step);
      const identify::Evaluation a = tobj.evaluate_unit(up), b = tobj.evaluate_unit(um);
      const double h = up[static_cast<std::size_t>(k)] - um[static_cast<std::size_t>(k)];
      for (Eigen::Index i = 0; i < Jr.rows(); ++i)
        Jr(i, k) = (a.residuals[static_cast<std::size_t>(i)] - b.residuals[static_cast<std::size_t>(i)]) / h;
    }
    std::printf("%s: %d free parameters, %zu residuals, %zu trial(s)\n", config_path.c_str(), p, e0.residuals.size(), fit.models().size());
    std::printf("one evaluation %.1f ms; Jacobian by differences (step %g) %.1f ms (%d evaluations), by sensitivities %.1f ms: %.2f evaluations' time\n",
                1e3 * t_eval, step, 1e3 * t_diff, p, 1e3 * t_sens, t_sens / t_eval);
    std::printf("%-28s %12s %14s %14s\n", "parameter", "|reference|", "differences", "sensitivities");
    for (int k = 0; k < p; ++k) {
      const auto& spec = obj.transform().specs()[static_cast<std::size_t>(obj.transform().free_indices()[static_cast<std::size_t>(k)])];
      const double n = Jr.col(k).norm();
      std::printf("%-28s %12.4g %14.3g %14.3g\n", spec.name.c_str(), n, (Jd.col(k) - Jr.col(k)).norm() / n, (Js.col(k) - Jr.col(k)).norm() / n);
    }
    std::printf("whole Jacobian (Frobenius)   %12.4g %14.3g %14.3g\n", Jr.norm(), (Jd - Jr).norm() / Jr.norm(), (Js - Jr).norm() / Jr.norm());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gaitid_jacobian_cost: %s\n", e.what());
    return 2;
  }
  return 0;
}

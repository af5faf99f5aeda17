// The stance metatarsal joint against its measured angle, evidence no fit uses (diagnose.hpp,
// MetatarsalCheck).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "diagnose_detail.hpp"
#include "gaitid/core/gait_model.hpp"
#include "gaitid/core/time_function.hpp"
#include "gaitid/identify/search.hpp"
#include "parallel.hpp"
#include "residual_covariance.hpp"

namespace gaitid::identify::detail {

namespace {
std::string stance_mtp(const StanceModel& m) { return "mtp_" + m.trial().stance_side; }

/// Whether `name` in a free-coordinate list is the stance metatarsal joint ("mtp_r", or "mtp_*" for it).
bool names_stance_mtp(const std::string& name, const std::string& side) { return name == "mtp_" + side || name == "mtp_*"; }

/// The measured stance metatarsal angle at the model's output times (rad; NaN where not finite).
std::vector<double> measured_mtp(const StanceModel& m) {
  const auto& tr = m.trial();
  const auto it = tr.coordinates.find(stance_mtp(m));
  std::vector<double> out;
  if (it == tr.coordinates.end()) return out;
  const auto& x = it->second;
  bool finite = std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
  if (finite) {
    const core::CubicSpline s(tr.time, x);
    for (double t : m.output_times()) out.push_back(s.value(t));
    return out;
  }
  // Gaps (a marker lost): linear between finite neighbours, NaN next to a gap.
  for (double t : m.output_times()) {
    const auto up = std::upper_bound(tr.time.begin(), tr.time.end(), t);
    const std::size_t i = up == tr.time.begin() ? 0 : std::min<std::size_t>(static_cast<std::size_t>(up - tr.time.begin()) - 1, tr.time.size() - 2);
    const double w = (t - tr.time[i]) / (tr.time[i + 1] - tr.time[i]);
    out.push_back((1 - w) * x[i] + w * x[i + 1]);
  }
  return out;
}

/// Adds `sim`'s squared errors (deg^2) against `meas` over the samples both have to `ss`, their number
/// to `count`, and raises `peak` to sim's largest angle (deg) there.
void against(const std::vector<double>& sim, const std::vector<double>& meas, double& ss, double& count, double& peak) {
  for (std::size_t k = 0; k < sim.size() && k < meas.size(); ++k) {
    if (!std::isfinite(meas[k]) || !std::isfinite(sim[k])) continue;
    const double e = (sim[k] - meas[k]) / kDeg;
    ss += e * e;
    ++count;
    peak = std::max(peak, sim[k] / kDeg);
  }
}

}  // namespace

std::string metatarsal_not_applicable(const StanceModel& m, const std::vector<std::string>& free) {
  const std::string& name = m.trial().name;
  if (!m.trial().coordinates.count(stance_mtp(m)))
    return "not applicable: trial '" + name + "' does not measure its stance metatarsal angle (" + stance_mtp(m) + ")";
  if (const auto d = m.trial().derived.find(stance_mtp(m)); d != m.trial().derived.end())
    return "not applicable: trial '" + name + "' does not measure its stance metatarsal angle: " + stance_mtp(m) + " is " + d->second;
  if (std::none_of(free.begin(), free.end(), [&](const std::string& nm) { return names_stance_mtp(nm, m.trial().stance_side); }))
    return "not applicable: the stance metatarsal joint of trial '" + name + "' is driven (model.free lacks " + stance_mtp(m) + ")";
  return "";
}

std::vector<std::shared_ptr<const StanceModel>> driven_stance_mtp(const std::vector<std::shared_ptr<const StanceModel>>& models, bool& other_free) {
  std::vector<std::shared_ptr<const StanceModel>> out;
  for (const auto& m : models) {
    ModelOptions o = m->base();
    const std::string side = m->trial().stance_side;
    o.free_coordinates.erase(std::remove_if(o.free_coordinates.begin(), o.free_coordinates.end(),
                                            [&](const std::string& nm) { return names_stance_mtp(nm, side); }),
                             o.free_coordinates.end());
    for (const auto& nm : o.free_coordinates) other_free |= nm.rfind("mtp_", 0) == 0;
    out.push_back(std::make_shared<StanceModel>(m->trial(), o));
  }
  return out;
}

MetatarsalCheck metatarsal_check(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                                 const std::vector<std::shared_ptr<const StanceModel>>& heldout, const Objective& base_obj,
                                 const std::vector<ParameterSpec>& baseline, const std::vector<double>& vbest, const Evaluation& e0,
                                 const ObjectiveOptions& oo, bool correlated, const SearchOptions& search,
                                 const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  MetatarsalCheck c;
  for (std::size_t j = 0; j < fit.size(); ++j) {
    c.note = metatarsal_not_applicable(*fit[j], base_obj.trial_options(j, vbest).free_coordinates);
    if (!c.note.empty()) return c;
  }
  std::vector<std::vector<double>> meas;
  for (const auto& m : fit) meas.push_back(measured_mtp(*m));
  double ss = 0, count = 0, peak = -std::numeric_limits<double>::infinity(), mpeak = peak;
  for (std::size_t j = 0; j < fit.size(); ++j) {
    const StanceSimulation sim = base_obj.simulate_trial(j, vbest);
    if (!sim.ok()) {
      c.note = "not computed: the baseline's simulation of trial '" + fit[j]->trial().name + "' failed";
      return c;
    }
    against(sim.mtp, meas[j], ss, count, peak);
    for (double v : meas[j])
      if (std::isfinite(v)) mpeak = std::max(mpeak, v / kDeg);
  }
  if (!(count > 0)) {
    c.note = "not computed: no finite measured metatarsal angle in the stance windows";
    return c;
  }
  ++c.evaluations;
  c.computed = true;
  c.measured_peak_deg = mpeak;
  c.baseline_rmse_deg = std::sqrt(ss / count);
  c.baseline_peak_deg = peak;
  c.baseline_channel_rmse = channel_rmse(e0);
  c.baseline_ankle_rmse_deg = c.baseline_channel_rmse[static_cast<std::size_t>(Channel::Ankle)];

  // The baseline refitted with the stance metatarsal joint driven by its measured angle.
  bool other_free = false;
  std::vector<std::shared_ptr<const StanceModel>> driven;
  try {
    driven = driven_stance_mtp(fit, other_free);
  } catch (const std::exception& ex) {
    c.driven_note = std::string("not run: ") + ex.what();
    return c;
  }
  c.driven_free = driven.front()->base().free_coordinates;
  std::vector<ParameterSpec> specs = baseline;
  int dropped = 0;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    specs[i].initial = vbest[i];
    const std::string base = split_trial_suffix(specs[i].name);
    if (!other_free && (base == "metatarsal.k" || base == "metatarsal.c")) {
      if (!specs[i].fixed) {
        ++dropped;
        c.driven_fixed.push_back(specs[i].name);
      }
      specs[i].fixed = true;
      specs[i].lower = specs[i].upper = vbest[i];
    }
  }
  const ParameterTransform tf(specs);
  const Objective obj(driven, tf, oo);
  // The baseline's own search (its starts include the initial point, the baseline fit), each channel's
  // noise level settled as the baseline's were (maximum likelihood: fit_channels, which is run_search
  // with weighting fixed), then the baseline's Levenberg-Marquardt polish. From the baseline fit alone a
  // local polish stays in the free joint's basin (subject01: ankle RMSE 1.95 -> 2.03 deg); with the
  // baseline's sigmas kept, the search reached 1.30 deg (2 dlnL 11.8) on subject01, the channels
  // weighted for the free joint's misfit. The statistic below is the same either way: each channel's
  // variance profiled out.
  const ChannelFit cf = fit_channels(driven, tf, oo, search, cancel);
  const SearchResult& sr = cf.search;
  c.evaluations += sr.evaluations;
  std::vector<double> u = sr.u_best.empty() ? tf.initial_unit() : sr.u_best;
  const Objective settled(driven, tf, cf.options);
  const LocalResult r = polish_lm(settled, u, 10, cancel, thread_count(search.threads), nullptr, search.jacobian == "sensitivities");
  c.evaluations += r.evaluations;
  // The search's best point or the polish's, whichever has the larger likelihood (the statistic below).
  const bool likelihood = oo.weighting == "likelihood";
  const auto rss0 = channel_rss(e0.residuals, e0.blocks), n_ch = channel_counts(e0.blocks);
  auto lr_of = [&](const Evaluation& e) {
    return e.failed || e.residuals.size() != e0.residuals.size() ? -std::numeric_limits<double>::infinity()
                                                                  : lr_statistic(rss0, channel_rss(e.residuals, e.blocks), n_ch, likelihood);
  };
  std::vector<double> values = tf.to_values(u);
  Evaluation ev = obj.evaluate_values(values, thread_count(search.threads));
  ++c.evaluations;
  if (!r.u_returned.empty()) {
    const std::vector<double> vp = tf.to_values(r.u_returned);
    Evaluation ep = obj.evaluate_values(vp, thread_count(search.threads));
    ++c.evaluations;
    if (lr_of(ep) > lr_of(ev)) {
      values = vp;
      ev = std::move(ep);
    }
  }
  for (const auto& s : specs) c.driven_names.push_back(s.name);
  c.driven_values = values;
  if (ev.failed || ev.residuals.size() != e0.residuals.size()) {
    c.driven_note = "its simulation fails at the refit's point";
  } else {
    c.driven_ok = true;
    c.driven_channel_rmse = channel_rmse(ev);
    c.driven_ankle_rmse_deg = c.driven_channel_rmse[static_cast<std::size_t>(Channel::Ankle)];
    c.driven_lrt = lr_of(ev);
    if (correlated) {
      Eigen::MatrixXd dr(static_cast<Eigen::Index>(ev.residuals.size()), 1);
      for (std::size_t i = 0; i < ev.residuals.size(); ++i) dr(static_cast<Eigen::Index>(i), 0) = ev.residuals[i] - e0.residuals[i];
      const double f = ar1_variance_inflation(ev, dr, 0);
      if (std::isfinite(f) && f > 0) c.driven_inflation = f;
    }
    const double n = static_cast<double>(e0.residuals.size());
    c.driven_delta_bic = -c.driven_lrt / c.driven_inflation - dropped * std::log(n);
    // Held-out trials (their shared parameters at the driven refit's values, each stride's own nuisance at
    // the model's value, as the candidates' held-out RMSE), their joints driven by their own measured angle.
    const bool measured_heldout = !heldout.empty() && std::all_of(heldout.begin(), heldout.end(), [](const auto& m) {
      return metatarsal_not_applicable(*m, m->base().free_coordinates).empty();
    });
    if (measured_heldout) {
      bool unused = false;
      const TrialSubset hs = shared_parameters(specs);
      const Evaluation eh = Objective(driven_stance_mtp(heldout, unused), ParameterTransform(hs.specs), oo).evaluate_values(hs.values(values));
      c.evaluations += static_cast<long>(heldout.size());
      if (!eh.failed) c.driven_heldout_rmse_deg = ankle_rmse_deg(eh);
    }
  }
  c.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

void metatarsal_candidate(MetatarsalCheck& c, const std::string& name, const Objective& obj, const std::vector<double>& values) {
  if (!c.computed) return;
  MetatarsalCheck::Candidate k;
  k.name = name;
  double ss = 0, count = 0, peak = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < obj.models().size(); ++j) {
    const StanceSimulation sim = obj.simulate_trial(j, values);
    ++c.evaluations;
    if (!sim.ok()) {
      c.candidates.push_back(k);
      return;
    }
    against(sim.mtp, measured_mtp(*obj.models()[j]), ss, count, peak);
  }
  if (count > 0) {
    k.rmse_deg = std::sqrt(ss / count);
    k.peak_deg = peak;
  }
  c.candidates.push_back(k);
}

void metatarsal_verdict(Diagnosis& d, double min_delta_bic, double alternative_delta_bic) {
  MetatarsalCheck& c = d.metatarsal;
  c.contradicts_verdict = c.unexplained = false;
  if (!c.computed || !c.driven_ok) return;
  Verdict& v = d.verdict;
  const std::string driven = "with the stance metatarsal joint driven by its measured angle the baseline reaches " + fmt(c.driven_ankle_rmse_deg, 3) +
                             " deg (dBIC " + fmt(c.driven_delta_bic, 1);
  if (v.cause == "none") {
    if (!(c.driven_delta_bic < -min_delta_bic)) return;
    c.unexplained = true;
    v.statement += "; but " + driven + "): the model's toes move otherwise than the measured ones (" + fmt(c.baseline_rmse_deg, 2) +
                   " deg RMS from the measured angle)";
    return;
  }
  const std::string& taken = v.cause == "inconclusive" ? v.flagged : v.cause;
  const auto k = std::find_if(c.candidates.begin(), c.candidates.end(), [&](const MetatarsalCheck::Candidate& x) { return x.name == taken; });
  const auto cr = std::find_if(d.candidates.begin(), d.candidates.end(), [&](const CandidateResult& x) { return x.name == taken; });
  if (k == c.candidates.end() || cr == d.candidates.end() || !(k->rmse_deg >= 0)) return;
  if (!(c.driven_delta_bic < cr->delta_bic - alternative_delta_bic)) return;
  c.contradicts_verdict = true;
  v.statement += "; but the measured metatarsal angle explains more: " + driven + " against " + fmt(cr->delta_bic, 1) + "), and " + taken +
                 " leaves the joint " + fmt(k->rmse_deg, 2) + " deg RMS from that angle (largest " + fmt(k->peak_deg, 1) + " against " +
                 fmt(c.measured_peak_deg, 1) + " deg measured; the baseline " + fmt(c.baseline_rmse_deg, 2) +
                 " deg RMS): read it as a stand-in for the joint's motion";
}

}  // namespace gaitid::identify::detail

namespace gaitid::identify {

std::vector<ParameterSpec> metatarsal_driven_specs(const Diagnosis& d) {
  const MetatarsalCheck& m = d.metatarsal;
  if (!m.computed || !m.driven_ok || m.driven_values.size() != d.baseline_specs.size()) return {};
  std::vector<ParameterSpec> specs = d.baseline_specs;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    ParameterSpec& s = specs[i];
    if (std::find(m.driven_fixed.begin(), m.driven_fixed.end(), s.name) != m.driven_fixed.end()) {
      s.fixed = true;
      s.initial = s.lower = s.upper = m.driven_values[i];
    } else if (!s.fixed) {
      s.initial = std::clamp(m.driven_values[i], s.lower, s.upper);
    }
  }
  return specs;
}

}  // namespace gaitid::identify

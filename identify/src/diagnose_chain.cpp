// diagnose_chain: include the named extension and diagnose again, until nothing more earns its place
// (diagnose.hpp, DiagnosisChain).
#include <algorithm>
#include <sstream>

#include "diagnose_detail.hpp"

namespace gaitid::identify {

using detail::fmt;

namespace {
/// A verdict that names a catalogue entry (not none, inconclusive or a residual no entry explains).
bool names_extension(const Verdict& v) { return v.flagged.empty() && v.cause != "none" && v.cause != "inconclusive" && !v.key.empty(); }
}  // namespace

DiagnosisChain diagnose_chain(const std::vector<std::shared_ptr<const StanceModel>>& fit,
                              const std::vector<std::shared_ptr<const StanceModel>>& heldout,
                              const std::vector<ParameterSpec>& baseline, const SearchOptions& baseline_search,
                              const ObjectiveOptions& objective_options, const DiagnoseOptions& options,
                              const std::atomic<bool>* cancel, const std::function<void(const std::string&)>& log) {
  DiagnosisChain ch;
  std::vector<ParameterSpec> specs = baseline;
  SearchOptions so = baseline_search;
  std::vector<std::shared_ptr<const StanceModel>> fit_now = fit, heldout_now = heldout;
  auto cap = [&](int round, const std::string& what) {
    if (round < options.max_rounds) return false;
    ch.stop = "the cap of " + std::to_string(options.max_rounds) + " round" + (options.max_rounds == 1 ? "" : "s") + " (diagnose.rounds); " +
              what + " without a further diagnosis";
    return true;
  };
  for (int round = 1;; ++round) {
    if (log && round > 1) log("round " + std::to_string(round) + ": diagnosing with " + ch.included.back() + " included");
    ch.rounds.push_back(diagnose(fit_now, heldout_now, specs, so, objective_options, options, cancel, log));
    const Diagnosis& d = ch.rounds.back();
    ch.extended = d.baseline_specs;
    if (cancel && cancel->load()) {
      ch.stop = "interrupted";
      break;
    }
    // The measured toe angle explains more than the verdict's entry (a stand-in), or explains what a none
    // verdict leaves: the next round drives the joint by it, from the check's driven refit.
    const MetatarsalCheck& m = d.metatarsal;
    if (std::vector<ParameterSpec> next = metatarsal_driven_specs(d); !next.empty() && (m.contradicts_verdict || m.unexplained)) {
      const auto unmeasured = std::find_if(heldout_now.begin(), heldout_now.end(), [](const auto& h) {
        return !detail::metatarsal_not_applicable(*h, h->base().free_coordinates).empty();
      });
      if (unmeasured != heldout_now.end()) {
        ch.stop = "the metatarsal check calls for the stance metatarsal joint driven by its measured angle, which a held-out trial cannot follow (" +
                  detail::metatarsal_not_applicable(**unmeasured, (*unmeasured)->base().free_coordinates) + ")";
        break;
      }
      try {
        bool other_free = false;
        fit_now = detail::driven_stance_mtp(fit_now, other_free);
        heldout_now = detail::driven_stance_mtp(heldout_now, other_free);
      } catch (const std::exception& ex) {
        ch.stop = std::string("the stance metatarsal joint could not be driven: ") + ex.what();
        break;
      }
      ch.included.push_back(kMetatarsalDriven);
      ch.gains.push_back({m.driven_ankle_rmse_deg, m.driven_heldout_rmse_deg, m.driven_delta_bic});
      ch.extended = next;
      ch.extended_free = m.driven_free;
      if (cap(round, "the joint driven")) break;
      specs = std::move(next);
      so.global = "none";
      so.starts = 1;
      so.local = "lm";
      continue;
    }
    if (!names_extension(d.verdict)) {
      ch.stop = round == 1 ? "the first diagnosis names no extension (" + d.verdict.cause + ")"
                           : "nothing more earns its place (round " + std::to_string(round) + ": " + d.verdict.cause + ")";
      break;
    }
    const auto c = std::find_if(d.candidates.begin(), d.candidates.end(), [&](const CandidateResult& k) { return k.name == d.verdict.cause; });
    if (c == d.candidates.end() || c->parameters.size() != specs.size() + 1) {
      ch.stop = "the named candidate's refit is missing";
      break;
    }
    // The next baseline: the candidate's refit, its extension parameter free within the catalogue's outer limits.
    const ExtensionParameter& ep = find_extension(c->name).parameter;
    std::vector<ParameterSpec> next = d.baseline_specs;
    for (std::size_t i = 0; i < next.size(); ++i)
      if (!next[i].fixed) next[i].initial = std::clamp(c->parameters[i].value, next[i].lower, next[i].upper);
    ParameterSpec x;
    x.name = ep.parameter;
    x.lower = std::min(ep.outer_lower, ep.outer_upper) * ep.to_model;
    x.upper = std::max(ep.outer_lower, ep.outer_upper) * ep.to_model;
    if (x.lower > x.upper) std::swap(x.lower, x.upper);
    x.log_scale = ep.log_scale && x.lower > 0;
    x.initial = std::clamp(c->parameters.back().value, x.lower, x.upper);
    next.push_back(x);
    ch.included.push_back(c->name);
    ch.gains.push_back({d.verdict.rmse_after_deg, d.verdict.heldout_after_deg, d.verdict.delta_bic});
    ch.extended = next;
    if (cap(round, c->name + " included")) break;
    specs = std::move(next);
    // A later baseline starts at the refit: a local polish, not a new global search.
    so.global = "none";
    so.starts = 1;
    so.local = "lm";
  }
  return ch;
}

std::string chain_text(const DiagnosisChain& c) {
  std::ostringstream o;
  o << "\nModel extended by the diagnosis (" << c.rounds.size() << " round" << (c.rounds.size() == 1 ? "" : "s") << ")\n";
  for (std::size_t i = 0; i < c.rounds.size(); ++i) {
    const Diagnosis& d = c.rounds[i];
    o << "  round " << i + 1 << ": baseline";
    for (std::size_t j = 0; j < i && j < c.included.size(); ++j)
      o << " + " << (c.included[j] == kMetatarsalDriven ? "the stance metatarsal joint driven" : c.included[j]);
    o << ": ankle RMSE " << fmt(d.residual.rmse_deg) << " deg";
    if (d.heldout_rmse_deg >= 0) o << " (held out " << fmt(d.heldout_rmse_deg) << ")";
    o << "; verdict " << d.verdict.cause;
    if (i < c.included.size() && c.included[i] == kMetatarsalDriven)
      o << (d.metatarsal.contradicts_verdict ? " (a stand-in, the metatarsal check says)" : " (the toes unexplained, the metatarsal check says)");
    if (i < c.included.size() && i < c.gains.size()) {
      const DiagnosisChain::Gain& g = c.gains[i];
      o << ": with " << (c.included[i] == kMetatarsalDriven ? "the stance metatarsal joint driven by its measured angle" : c.included[i]) << " "
        << fmt(g.rmse_after_deg) << " deg" << (g.heldout_after_deg >= 0 ? " (held out " + fmt(g.heldout_after_deg) + ")" : std::string())
        << ", dBIC " << fmt(g.delta_bic, 1);
    }
    o << "\n";
  }
  o << "  stopped: " << c.stop << "\n";
  o << "  extended model (DIR/extended.yaml):";
  for (const auto& p : c.extended) o << " " << p.name << " = " << fmt(p.initial, 5) << (p.fixed ? " (fixed)" : "");
  if (!c.extended_free.empty()) {
    o << "; free coordinates";
    for (const auto& f : c.extended_free) o << " " << f;
    o << " (the stance metatarsal joint driven)";
  }
  o << "\n";
  return o.str();
}

}  // namespace gaitid::identify

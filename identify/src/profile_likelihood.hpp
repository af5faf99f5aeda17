#pragma once
/// \file profile_likelihood.hpp
/// Profile-likelihood 95 % intervals of a fit (internal; make_report calls it for fits with at most
/// ReportOptions::profile_max_free free parameters): for each free parameter and side, walk out from
/// the fit re-fitting the others (BOBYQA through the optimizer interface) until the residual sum of
/// squares crosses RSS_min + chi2(1, 0.95) s^2, then bisect.
#include <Eigen/Core>
#include <vector>

#include "gaitid/identify/report.hpp"

namespace gaitid::identify::detail {

/// Fills profiled, profile_lo/hi and profile_note of r.parameters and r.profile_evaluations.
/// `cov_u` is the unit-box covariance of the Jacobian pass (sets each walk's first step), `rss0` the
/// fit's residual sum of squares, `inflation` each free parameter's variance over the white-noise one
/// (1 with white intervals): the chi2 threshold of its profile is scaled by it.
void add_profile_intervals(const Objective& objective, const SearchResult& s, const Eigen::MatrixXd& cov_u, double rss0,
                           const ReportOptions& options, FitReport& r, const std::vector<double>& inflation);

}  // namespace gaitid::identify::detail

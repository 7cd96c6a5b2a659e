// sectan::diagnosis: nonlinear least squares of a candidate (a set of effects) with Ceres.
//
// One residual block per run: the run's simulated measured speed minus the data, differentiated
// by ceres::Jet through simulate_run. Parameter blocks: the effects' parameters (shared by every
// run) and each run's start, a nuisance: the predicted *measurement* at the first sample (the
// state u0 plus the output offsets, e.g. a sensor bias), so that fit_settings::band can hold it
// near the measured start (fit/start.hpp). Physical bounds go to Ceres; standard errors come
// from ceres::Covariance (the caller scales them by the residual variance).
#pragma once

#include <sectan/diagnosis/fit/start.hpp>
#include <sectan/diagnosis/model/simulate.hpp>

#include <Eigen/Eigenvalues>

#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <ceres/dynamic_autodiff_cost_function.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <vector>

namespace sectan::diagnosis {

/// The effects of a candidate with their parameter layout (effect after effect).
struct candidate_spec {
    std::vector<effect_ptr> effects;
    [[nodiscard]] std::size_t size() const {
        std::size_t n = 0;
        for (const auto& e : effects) n += e->size();
        return n;
    }
    [[nodiscard]] std::vector<std::string> keys() const {
        std::vector<std::string> k;
        for (const auto& e : effects)
            for (const auto& p : e->param_names()) k.push_back(e->id() + "." + p);
        return k;
    }
    [[nodiscard]] std::vector<std::string> ids() const {
        std::vector<std::string> k;
        for (const auto& e : effects) k.push_back(e->id());
        return k;
    }
    /// The effects' physical bounds in parameter order (NaN: none).
    [[nodiscard]] std::vector<double> lower_bounds() const { return concat(&effect::lower_bounds); }
    [[nodiscard]] std::vector<double> upper_bounds() const { return concat(&effect::upper_bounds); }
    /// Parameters with lower == upper (fixed by a prior, model/priors.hpp): not fitted.
    [[nodiscard]] std::vector<int> fixed_indices() const {
        const auto lo = lower_bounds(), hi = upper_bounds();
        std::vector<int> f;
        for (std::size_t k = 0; k < lo.size(); ++k)
            if (lo[k] == hi[k]) f.push_back(int(k));
        return f;
    }

private:
    template <class Member>
    [[nodiscard]] std::vector<double> concat(Member member) const {
        std::vector<double> out;
        for (const auto& e : effects) {
            const auto v = ((*e).*member)();
            out.insert(out.end(), v.begin(), v.end());
        }
        return out;
    }
};

struct fit_result {
    std::vector<double> theta;     ///< effect parameters
    std::vector<double> u0;        ///< per fitted run (same order as the `runs` argument)
    std::vector<double> cov_diag;  ///< diag((J^T J)^-1) for theta; empty when not computed/singular
    std::vector<char> cov_null;    ///< per theta: zero variance, or part of a null direction of the covariance
    double rss = 0;                ///< sum of squared residuals (m/s)^2
    std::size_t n = 0;             ///< residual count
    bool usable = false;
    int iterations = 0;
};

namespace detail {

struct run_cost {
    const nominal_model* model;
    const run_data* run;
    const std::vector<effect_ptr>* effects;
    int substeps;
    std::size_t n_theta;

    template <class T>
    bool operator()(T const* const* params, T* residuals) const {
        std::vector<active_effect<T>> active;
        std::size_t off = 0;
        for (const auto& e : *effects) {
            active.push_back({e.get(), params[0] + off});
            off += e->size();
        }
        T u0 = params[n_theta > 0 ? 1 : 0][0]; // the predicted measurement at t[0]...
        for (const auto& a : active)
            if (a.e->has_output()) u0 -= a.e->output(a.p, *run, 0); // ...less the output offsets
        simulate_run<T>(*model, active, *run, u0, substeps, residuals);
        for (std::size_t i = 0; i < run->size(); ++i) {
            residuals[i] -= run->speed[i];
            using std::isfinite;
            if (!isfinite(residuals[i])) return false;
        }
        return true;
    }
};

} // namespace detail

struct fit_settings {
    int max_iterations = 60;
    bool covariance = false;
    bool fix_theta = false; ///< fit only the initial speeds (held-out prediction)
    const start_band* band = nullptr; ///< per data run: bounds of the predicted first measurement
};

/// Sum of the output offsets (sensor bias, current...) of `theta` at run's first sample.
[[nodiscard]] inline double start_offset(const candidate_spec& spec, const std::vector<double>& theta,
                                         const run_data& run) {
    double o = 0;
    std::size_t off = 0;
    for (const auto& e : spec.effects) {
        if (e->has_output()) o += e->output(theta.data() + off, run, 0);
        off += e->size();
    }
    return o;
}

namespace detail {

/// Per parameter: zero or non-finite variance, or a share of a null direction of the correlation
/// matrix (a pseudo-inverse drops such directions, so their variance reads as exact).
[[nodiscard]] inline std::vector<char> null_directions(const std::vector<double>& c, std::size_t p) {
    std::vector<char> null(p, 0);
    Eigen::MatrixXd r(p, p);
    bool ok = true;
    for (std::size_t i = 0; i < p; ++i)
        if (!(std::isfinite(c[i * p + i]) && c[i * p + i] > 0)) null[i] = 1, ok = false;
    if (!ok) return null;
    for (std::size_t i = 0; i < p; ++i)
        for (std::size_t j = 0; j < p; ++j) r(i, j) = c[i * p + j] / std::sqrt(c[i * p + i] * c[j * p + j]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(r);
    for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k)
        if (!(es.eigenvalues()(k) > 1e-9 * double(p)))
            for (std::size_t i = 0; i < p; ++i)
                if (std::abs(es.eigenvectors()(Eigen::Index(i), k)) > 0.1) null[i] = 1;
    return null;
}

/// null_directions over the free coordinates only (a fixed one has zero variance by design).
[[nodiscard]] inline std::vector<char> null_directions_free(const std::vector<double>& c, std::size_t p,
                                                            const std::vector<int>& fixed) {
    if (fixed.empty()) return null_directions(c, p);
    std::vector<std::size_t> free;
    for (std::size_t k = 0; k < p; ++k)
        if (std::find(fixed.begin(), fixed.end(), int(k)) == fixed.end()) free.push_back(k);
    std::vector<double> sub(free.size() * free.size());
    for (std::size_t i = 0; i < free.size(); ++i)
        for (std::size_t j = 0; j < free.size(); ++j) sub[i * free.size() + j] = c[free[i] * p + free[j]];
    const auto n = null_directions(sub, free.size());
    std::vector<char> out(p, 0);
    for (std::size_t i = 0; i < free.size(); ++i) out[free[i]] = n[i];
    return out;
}

} // namespace detail

/// Fits `spec` on the listed runs from theta0 and per-run initial speeds u0.
[[nodiscard]] inline fit_result fit_candidate(const nominal_model& m, const trial_data& data,
                                              const std::vector<std::size_t>& runs, const candidate_spec& spec,
                                              std::vector<double> theta0, std::vector<double> u0,
                                              const fit_settings& settings = {}) {
    const std::size_t p = spec.size();
    fit_result res;
    res.theta = std::move(theta0);
    res.u0 = std::move(u0);
    ceres::Problem::Options po;
    ceres::Problem problem(po);
    const auto lo = spec.lower_bounds(), hi = spec.upper_bounds();
    for (std::size_t k = 0; k < p; ++k) { // start inside the bounds
        if (!std::isnan(lo[k])) res.theta[k] = std::max(res.theta[k], lo[k]);
        if (!std::isnan(hi[k])) res.theta[k] = std::min(res.theta[k], hi[k]);
    }
    // The start parameter is the predicted first measurement. A band holds it by an active set:
    // the fit runs with every start free; a start that ends outside its band is fixed at the
    // nearest edge and the fit repeated (each start is one number, so where the fit is locally
    // convex the constrained optimum lies on that edge). Smooth maps were tried first: Ceres'
    // box bounds made LM crawl along the active bound (44 iterations instead of 5 on KVLCC2), a
    // tanh saturates into a flat trap at the wrong edge, and sin is stationary at the edges, so
    // LM stopped short of the optimum there (per-run refits that did not move).
    auto band_lo = [&](std::size_t r) { return settings.band->lo[runs[r]]; };
    auto band_hi = [&](std::size_t r) { return settings.band->hi[runs[r]]; };
    for (std::size_t r = 0; r < runs.size(); ++r) {
        res.u0[r] += start_offset(spec, res.theta, data.runs[runs[r]]);
        if (settings.band) res.u0[r] = std::clamp(res.u0[r], band_lo(r), std::max(band_lo(r), band_hi(r)));
    }
    for (std::size_t r = 0; r < runs.size(); ++r) {
        const run_data& run = data.runs[runs[r]];
        auto* cost = new ceres::DynamicAutoDiffCostFunction<detail::run_cost, jet_stride>(
            new detail::run_cost{&m, &run, &spec.effects, choose_substeps(m, run), p});
        std::vector<double*> blocks;
        if (p > 0) {
            cost->AddParameterBlock(int(p));
            blocks.push_back(res.theta.data());
        }
        cost->AddParameterBlock(1);
        blocks.push_back(&res.u0[r]);
        cost->SetNumResiduals(int(run.size()));
        problem.AddResidualBlock(cost, nullptr, blocks);
        if (settings.band && !(band_hi(r) > band_lo(r)))
            problem.SetParameterBlockConstant(&res.u0[r]); // zero noise: the start is the measurement
        res.n += run.size();
    }
    const auto fixed = spec.fixed_indices(); // lower == upper: a fixed prior (model/priors.hpp)
    if (p > 0) {
        for (std::size_t k = 0; k < p; ++k) {
            if (std::find(fixed.begin(), fixed.end(), int(k)) != fixed.end()) continue; // Ceres wants lower < upper
            if (!std::isnan(lo[k])) problem.SetParameterLowerBound(res.theta.data(), int(k), lo[k]);
            if (!std::isnan(hi[k])) problem.SetParameterUpperBound(res.theta.data(), int(k), hi[k]);
        }
        if (settings.fix_theta || fixed.size() == p) problem.SetParameterBlockConstant(res.theta.data());
        else if (!fixed.empty()) problem.SetManifold(res.theta.data(), new ceres::SubsetManifold(int(p), fixed));
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = settings.max_iterations;
    so.function_tolerance = 1e-10;
    so.parameter_tolerance = 1e-10;
    so.gradient_tolerance = 1e-14;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    res.iterations = int(summary.iterations.size());
    // The active set: at most one more solve per run (a fixed start is never released).
    for (std::size_t round = 0; settings.band && round < runs.size() && summary.IsSolutionUsable(); ++round) {
        bool moved = false;
        for (std::size_t r = 0; r < runs.size(); ++r) {
            if (problem.IsParameterBlockConstant(&res.u0[r])) continue;
            const double edge = std::clamp(res.u0[r], band_lo(r), band_hi(r));
            if (edge == res.u0[r]) continue;
            res.u0[r] = edge;
            problem.SetParameterBlockConstant(&res.u0[r]);
            moved = true;
        }
        if (!moved) break;
        ceres::Solve(so, &problem, &summary);
        res.iterations += int(summary.iterations.size());
    }
    res.usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
    res.rss = 2.0 * summary.final_cost;
    for (std::size_t r = 0; r < runs.size(); ++r) res.u0[r] -= start_offset(spec, res.theta, data.runs[runs[r]]);
    if (settings.covariance && p > fixed.size() && res.usable && !settings.fix_theta) {
        ceres::Covariance::Options co;
        co.algorithm_type = ceres::DENSE_SVD;
        co.null_space_rank = -1;
        co.num_threads = 1;
        ceres::Covariance cov(co);
        std::vector<std::pair<const double*, const double*>> blocks{{res.theta.data(), res.theta.data()}};
        if (cov.Compute(blocks, &problem)) {
            std::vector<double> c(p * p);
            cov.GetCovarianceBlock(res.theta.data(), res.theta.data(), c.data());
            for (std::size_t k = 0; k < p; ++k) res.cov_diag.push_back(c[k * p + k]);
            res.cov_null = detail::null_directions_free(c, p, fixed);
        } else
            res.cov_null.assign(p, 1);
    }
    return res;
}

/// Initial guesses for a candidate: the effects' own guesses, concatenated.
[[nodiscard]] inline std::vector<double> initial_theta(const candidate_spec& spec, const nominal_model& m,
                                                       const trial_data& data) {
    std::vector<double> th;
    for (const auto& e : spec.effects) {
        auto g = e->initial_guess(m, data);
        th.insert(th.end(), g.begin(), g.end());
    }
    return th;
}

/// Starting points: the initial guess, then each effect's restarts (others at their guesses).
[[nodiscard]] inline std::vector<std::vector<double>> starting_points(const candidate_spec& spec,
                                                                      const nominal_model& m,
                                                                      const trial_data& data) {
    std::vector<std::vector<double>> starts{initial_theta(spec, m, data)};
    std::size_t off = 0;
    for (const auto& e : spec.effects) {
        for (const auto& r : e->restarts(m, data)) {
            auto s = starts.front();
            std::copy(r.begin(), r.end(), s.begin() + std::ptrdiff_t(off));
            starts.push_back(std::move(s));
        }
        off += e->size();
    }
    return starts;
}

} // namespace sectan::diagnosis

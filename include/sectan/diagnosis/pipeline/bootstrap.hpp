// sectan::diagnosis: bootstrap intervals of a fitted candidate (`--bootstrap N --seed S`).
//
// The formal (Ceres) standard errors assume the residual is noise; on real data it is mostly
// model error, shared within a run, and they come out far too small (docs/kvlcc2.md). The
// bootstrap resamples what is independent:
// - several runs: whole runs, with replacement (a run's residual stays together);
// - one run: the full fit's residual in moving blocks (Kuensch 1989), added back to the fitted
//   speed; the block length keeps the residual's correlation inside a block (block_length()).
// Each resample is refitted from the full-data fit (a warm start), with each run's start held in
// its band, at full resolution. Intervals are expanded percentile intervals at `level` (the
// percentile read further out with few runs: expanded_tail()); the standard error is the
// standard deviation of the refits. The held-out shrink is resampled over the same units
// without refitting: each run's held-out error is already a prediction by parameters that did
// not see it (leave-one-run-out or the holdout file), so resampling runs resamples the score.
//
// Deterministic for a seed whatever the number of jobs: resample i draws from its own generator
// seeded by (seed, i), and its result goes to slot i.
#pragma once

#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/fit/holdout.hpp>
#include <sectan/diagnosis/fit/scale.hpp>
#include <sectan/diagnosis/pipeline/bootstrap_settings.hpp>
#include <sectan/diagnosis/pipeline/diagnose.hpp>
#include <sectan/diagnosis/pipeline/parallel.hpp>
#include <sectan/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace sectan::diagnosis {

struct bootstrap_param {
    std::string key;
    double estimate = NAN, formal_stderr = NAN; ///< the full fit's value and Ceres standard error
    double stderr_boot = NAN, lo = NAN, hi = NAN;
    bool formal_trusted = true; ///< the two standard errors agree within `disagreement`
};

struct bootstrap_result {
    std::vector<std::string> effects;  ///< the candidate bootstrapped
    std::string method;                ///< "runs" or "blocks"
    std::size_t resamples = 0, usable = 0;
    std::uint64_t seed = 0;
    double level = 0;
    std::size_t units = 0;             ///< runs, or blocks per resample
    std::size_t block_length = 0;      ///< samples per block ("blocks" only)
    double tail = NAN;                 ///< each interval end is this percentile (expanded_tail())
    std::vector<bootstrap_param> params;
    std::vector<std::vector<double>> draws; ///< per resample: the refitted parameters (empty: the refit failed)
    double shrink = NAN, shrink_lo = NAN, shrink_hi = NAN;
    std::vector<std::string> warnings;
};

namespace detail {

/// Percentile q in [0, 1] of sorted `x`, linearly interpolated (Hyndman-Fan type 7).
[[nodiscard]] inline double percentile(const std::vector<double>& x, double q) {
    if (x.empty()) return NAN;
    const double h = q * double(x.size() - 1);
    const auto i = std::size_t(std::floor(h));
    return i + 1 < x.size() ? x[i] + (h - double(i)) * (x[i + 1] - x[i]) : x.back();
}

[[nodiscard]] inline double sample_stddev(const std::vector<double>& x) {
    if (x.size() < 2) return NAN;
    double mean = 0, s = 0;
    for (double v : x) mean += v;
    mean /= double(x.size());
    for (double v : x) s += (v - mean) * (v - mean);
    return std::sqrt(s / double(x.size() - 1));
}

/// Upper quantile t with P(T > t) = p of Student's t with nu degrees of freedom: bisection on
/// the CDF by Simpson's rule (by hand: no Debian package we use offers it; Boost.Math is not a
/// dependency). Accurate to ~1e-6 for nu >= 1 and p >= 1e-4.
[[nodiscard]] inline double student_t_upper(double p, double nu) {
    const double c = std::exp(std::lgamma((nu + 1) / 2) - std::lgamma(nu / 2)) / std::sqrt(nu * std::acos(-1.0));
    auto tail = [&](double t) { // P(T > t) = 1/2 - int_0^t f
        constexpr int n = 2000;
        const double h = t / n;
        auto f = [&](double x) { return c * std::pow(1 + x * x / nu, -(nu + 1) / 2); };
        double s = f(0) + f(t);
        for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(i * h);
        return 0.5 - s * h / 3;
    };
    double lo = 0, hi = 1e3;
    for (int i = 0; i < 60; ++i) (tail((lo + hi) / 2) > p ? lo : hi) = (lo + hi) / 2;
    return (lo + hi) / 2;
}

/// The tail probability the percentiles are read at for a two-sided `level` with n resampling
/// units: the expanded percentile interval (Hesterberg 2015, "What teachers should know about the
/// bootstrap"). With few units a plain percentile interval is too narrow twice over: the
/// bootstrap spread is sqrt((n-1)/n) of the true one, and the spread itself is uncertain
/// (Student's t with n-1 degrees of freedom); so read it at Phi(-sqrt(n/(n-1)) t_{n-1}).
[[nodiscard]] inline double expanded_tail(double level, std::size_t n) {
    const double a = (1 - level) / 2;
    if (n < 2) return a;
    const double nu = double(n - 1);
    const double z = std::sqrt(double(n) / nu) * student_t_upper(a, nu);
    return 0.5 * std::erfc(z / std::sqrt(2.0));
}

inline std::mt19937_64 resample_rng(std::uint64_t seed, std::size_t i, std::uint32_t stream) {
    std::seed_seq s{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(i), std::uint32_t(std::uint64_t(i) >> 32), stream};
    return std::mt19937_64(s);
}

/// Moving-block indices: ceil(n / L) block starts uniform in [0, n - L], concatenated, cut to n.
[[nodiscard]] inline std::vector<std::size_t> block_indices(std::mt19937_64& rng, std::size_t n, std::size_t L,
                                                            const bootstrap_draw& draw) {
    const std::size_t starts = n - L + 1, blocks = (n + L - 1) / L;
    std::vector<std::size_t> idx;
    idx.reserve(blocks * L);
    // draw() picks among `starts` positions; only the first `blocks` of them are used.
    const auto pick = draw(rng, starts);
    for (std::size_t b = 0; b < blocks && idx.size() < n; ++b)
        for (std::size_t j = 0; j < L && idx.size() < n; ++j) idx.push_back(pick[b % pick.size()] + j);
    return idx;
}

} // namespace detail

/// Block length for a residual of n samples: at least n^(1/3) (the usual rate), and three
/// correlation times -1/ln(rho1) of the lag-1 autocorrelation rho1, so that the correlation across
/// a block edge is below e^-3 = 5 % of the lag-0 one; at most n / 4 (four blocks still vary).
[[nodiscard]] inline std::size_t block_length(const std::vector<double>& e) {
    const std::size_t n = e.size();
    if (n < 8) return 1;
    double mean = 0, c0 = 0, c1 = 0;
    for (double v : e) mean += v;
    mean /= double(n);
    for (std::size_t i = 0; i < n; ++i) {
        c0 += (e[i] - mean) * (e[i] - mean);
        if (i + 1 < n) c1 += (e[i] - mean) * (e[i + 1] - mean);
    }
    const double rho = c0 > 0 ? c1 / c0 : 0;
    double L = std::cbrt(double(n));
    if (rho > 0 && rho < 1) L = std::max(L, -3.0 / std::log(rho));
    if (!(rho < 1)) L = double(n) / 4;
    return std::clamp<std::size_t>(std::size_t(std::ceil(L)), 1, n / 4);
}

/// The held-out score of the candidate and of the nominal model, per resampling unit (a run, or
/// one sample when there is a single run): squared-error sums and counts.
struct heldout_units {
    std::vector<double> rss_candidate, rss_nominal;
    std::vector<std::size_t> n;
    double sigma = 0;      ///< noise sigma of the scored trials (the gaps' reference)
    std::size_t block = 0; ///< 0: the units are runs; else samples, resampled in blocks this long
};

/// The full shrink and its expanded percentile interval, 1 - gap_c / gap_nominal over
/// s.resamples resamples of u's units.
inline void bootstrap_shrink(const heldout_units& u, const bootstrap_settings& s, bootstrap_result& out) {
    auto shrink_of = [&](const std::vector<std::size_t>& idx) {
        double rc = 0, rn = 0, n = 0;
        for (auto i : idx) rc += u.rss_candidate[i], rn += u.rss_nominal[i], n += double(u.n[i]);
        const double gn = gap_of(std::sqrt(rn / n), u.sigma);
        return gn > 0 ? 1 - gap_of(std::sqrt(rc / n), u.sigma) / gn : 0.0;
    };
    std::vector<std::size_t> all(u.n.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    out.shrink = shrink_of(all);
    std::vector<double> x;
    for (std::size_t i = 0; i < s.resamples; ++i) {
        auto rng = detail::resample_rng(s.seed, i, 1);
        x.push_back(shrink_of(u.block > 0 ? detail::block_indices(rng, all.size(), u.block, s.draw) : s.draw(rng, all.size())));
    }
    std::sort(x.begin(), x.end());
    const double a = detail::expanded_tail(s.level, u.block > 0 ? (all.size() + u.block - 1) / u.block : all.size());
    out.shrink_lo = detail::percentile(x, a);
    out.shrink_hi = detail::percentile(x, 1 - a);
}

namespace detail {

/// Residual of `spec` at `theta` on run k of `t`, its start fitted with theta frozen (held in
/// `band`).
inline std::vector<double> predicted_residual(const nominal_model& m, const trial_data& t, std::size_t k,
                                             const candidate_spec& spec, const std::vector<double>& theta,
                                             const start_band* band) {
    fit_settings fixed;
    fixed.fix_theta = true;
    fixed.band = band;
    const auto& run = t.runs[k];
    const auto f = fit_candidate(m, t, {k}, spec, theta, {run.speed.front()}, fixed);
    const auto y = simulate_run(m, spec.effects, theta, run, f.u0[0]);
    std::vector<double> e(y.size());
    for (std::size_t i = 0; i < y.size(); ++i) e[i] = run.speed[i] - y[i];
    return e;
}

} // namespace detail

/// The held-out units of candidate c of `d`: the runs the shrink was scored on (the holdout
/// file's, else the data's under leave-one-run-out), or, when that is one run, its samples in
/// blocks (`block`, 0: block_length() of the candidate's residual there).
[[nodiscard]] inline heldout_units heldout_units_of(const nominal_model& m, const trial_data& data, const diagnosis& d,
                                                    const candidate_result& c, const trial_data* holdout,
                                                    const holdout_summary* hs, std::size_t block = 0) {
    heldout_units u;
    const trial_data& t = holdout ? *holdout : data;
    u.sigma = holdout ? hs->noise.sigma : d.noise.sigma;
    const auto& nominal_rms = holdout ? hs->nominal_run_rms : d.nominal.heldout_run_rms;
    if (t.runs.size() > 1) {
        for (std::size_t k = 0; k < t.runs.size(); ++k) {
            const double n = double(t.runs[k].size());
            u.rss_candidate.push_back(c.heldout_run_rms[k] * c.heldout_run_rms[k] * n);
            u.rss_nominal.push_back(nominal_rms[k] * nominal_rms[k] * n);
            u.n.push_back(t.runs[k].size());
        }
        return u;
    }
    const start_band* band = holdout ? &hs->band : &d.band;
    const auto e = detail::predicted_residual(m, t, 0, c.spec, c.params, band->empty() ? nullptr : band);
    for (double r : detail::predicted_residual(m, t, 0, {}, {}, band->empty() ? nullptr : band))
        u.rss_nominal.push_back(r * r);
    for (double r : e) u.rss_candidate.push_back(r * r);
    u.n.assign(e.size(), 1);
    u.block = block > 0 ? std::min(block, e.size()) : block_length(e);
    return u;
}

/// Bootstraps the parameters of `c` (fitted on all runs of `data`, starts in `band`) and, with
/// `heldout`, its held-out shrink. Runs on `jobs` threads.
[[nodiscard]] inline bootstrap_result bootstrap_candidate(const nominal_model& m, const trial_data& data,
                                                          const candidate_result& c, const start_band& band,
                                                          const bootstrap_settings& s, unsigned jobs = 1,
                                                          const std::optional<heldout_units>& heldout = {}) {
    if (!(s.level > 0 && s.level < 1))
        throw sectan::input_error(sectan::message("bootstrap level = ", s.level, " must lie in (0, 1)"));
    if (!(s.disagreement > 1))
        throw sectan::input_error(sectan::message("bootstrap disagreement = ", s.disagreement, " must exceed 1"));
    bootstrap_result out;
    out.effects = c.spec.ids();
    out.resamples = s.resamples;
    out.seed = s.seed;
    out.level = s.level;
    if (!c.usable || c.spec.size() == 0 || s.resamples == 0 || data.runs.empty()) return out;
    const std::size_t runs = data.runs.size();
    out.method = runs > 1 ? "runs" : "blocks";
    std::vector<double> fitted, residual; // one run: the full fit's speed and residual
    if (runs == 1) {
        const auto& run = data.runs[0];
        fitted = simulate_run(m, c.spec.effects, c.params, run, c.u0[0]);
        for (std::size_t i = 0; i < run.size(); ++i) residual.push_back(run.speed[i] - fitted[i]);
        out.block_length = s.block > 0 ? std::min(s.block, run.size()) : block_length(residual);
        out.units = (run.size() + out.block_length - 1) / out.block_length;
    } else
        out.units = runs;
    out.draws.assign(s.resamples, {});
    parallel_for(s.resamples, jobs, [&](std::size_t i) {
        auto rng = detail::resample_rng(s.seed, i, 0);
        trial_data sub;
        sub.source = data.source;
        std::vector<double> u0;
        start_band b;
        if (runs > 1) {
            b.sigma = band.sigma, b.n_sigma = band.n_sigma, b.samples = band.samples;
            for (auto k : s.draw(rng, runs)) {
                sub.runs.push_back(data.runs[k]);
                u0.push_back(c.u0[k]);
                if (band.empty()) continue;
                b.runs.push_back(band.runs[k]);
                b.measured.push_back(band.measured[k]), b.lo.push_back(band.lo[k]), b.hi.push_back(band.hi[k]);
            }
        } else {
            sub.runs.push_back(data.runs[0]);
            auto& y = sub.runs[0].speed;
            const auto idx = detail::block_indices(rng, y.size(), out.block_length, s.draw);
            for (std::size_t j = 0; j < y.size(); ++j) y[j] = fitted[j] + residual[idx[j]];
            u0 = c.u0;
            b = make_start_band(sub, band.sigma, band.n_sigma, band.samples); // the resample's own start
        }
        fit_settings fs;
        fs.band = band.empty() ? nullptr : &b;
        const auto f = fit_candidate(m, sub, all_runs(sub), c.spec, c.params, u0, fs);
        if (f.usable) out.draws[i] = f.theta;
    });
    const auto keys = c.spec.keys();
    out.tail = detail::expanded_tail(s.level, out.units);
    const double a = out.tail;
    for (std::size_t q = 0; q < keys.size(); ++q) {
        std::vector<double> x;
        for (const auto& d : out.draws)
            if (!d.empty()) x.push_back(d[q]);
        std::sort(x.begin(), x.end());
        bootstrap_param p;
        p.key = keys[q];
        p.estimate = c.params[q];
        p.formal_stderr = q < c.stderr_params.size() ? c.stderr_params[q] : NAN;
        p.stderr_boot = detail::sample_stddev(x);
        p.lo = detail::percentile(x, a);
        p.hi = detail::percentile(x, 1 - a);
        const double ratio = p.stderr_boot / p.formal_stderr;
        p.formal_trusted = ratio <= s.disagreement && ratio >= 1 / s.disagreement;
        if (!p.formal_trusted)
            out.warnings.push_back(sectan::message(
                "bootstrap standard error of ", p.key, " (+-", detail::g3(p.stderr_boot), ") is ", detail::g3(ratio),
                " times the formal one (+-", detail::g3(p.formal_stderr), "): the formal errors are not to be trusted",
                ratio < 1 ? " (nor, from few runs, a bootstrap spread below them: it may be the bootstrap's own noise)" : ""));
        out.params.push_back(p);
        out.usable = x.size();
    }
    if (out.usable * 2 < s.resamples)
        out.warnings.push_back(sectan::message("only ", out.usable, " of ", s.resamples,
                                               " bootstrap resamples could be refitted: the intervals are unreliable"));
    // Fewer than one refit expected beyond an interval end: the percentile is read between the
    // two most extreme refits, which fall short of it (10 runs at 95 %, tail 0.85 %: 39 resamples
    // cover the true value in 24 of 30 seeded cases, 199 in 26, as often as the normal-theory
    // interval; docs/diagnosis.md, "Coverage of the bootstrap"). Not with 2-4 runs: there the
    // extremes are meant (the range of the few distinct resamples; warned below).
    if (out.usable > 0 && double(out.usable) * a < 1 && !(runs > 1 && runs < 5))
        out.warnings.push_back(sectan::message(
            out.usable, " bootstrap resamples are too few for intervals read at the ", detail::g3(100 * a),
            " % and ", detail::g3(100 - 100 * a), " % points: their ends are the extreme refits, so the intervals are too narrow; use at least ",
            std::size_t(std::ceil(1 / a)), " resamples"));
    if (runs > 1 && runs < 5) {
        std::size_t distinct = 1; // C(2R-1, R) multisets of R runs
        for (std::size_t k = 1; k <= runs; ++k) distinct = distinct * (runs - 1 + k) / k;
        out.warnings.push_back(sectan::message("with ", runs, " runs the run-level bootstrap has only ", distinct,
                                               " distinct resamples: its intervals are coarse"));
    }
    if (heldout) bootstrap_shrink(*heldout, s, out);
    return out;
}

} // namespace sectan::diagnosis

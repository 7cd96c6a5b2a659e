// sectan: any callable F(t) as a forcing, by adaptive piecewise-cubic resampling with an error band.
//
// On each panel F is replaced by the cubic through four samples; three more samples estimate the
// interpolation error, and twice that estimate (plus rounding) becomes the panel's band: the
// lower bound is driven by p - band and the upper bound by p + band, so the result is still a
// bracket as long as the estimate holds. The convolution of the cubic with the decay kernel is
// exact (the quadrature of the interpolant), panels are refined until the band is below the
// tolerance. For a black box the guarantee rests on this error estimate; a forcing with a closed
// form (sectan::forcing::*) gives a certified bracket.
#pragma once

#include <sectan/forcing.hpp>

#include <array>
#include <cmath>
#include <vector>

namespace sectan::forcing {

template <class T = double>
class sampled {
public:
    using scalar_type = T;

    /// Resamples `f` on [t0, t1] until every panel's band is <= tol (or the panel is 1e-10 of
    /// the span wide: a jump then gets a band as wide as the values the panel saw).
    template <class F>
    sampled(const F& f, T t0, T t1, T tol) {
        if (!(t1 > t0)) throw invalid_argument(detail::message("sampled forcing: t1 = ", t1, " must be > t0 = ", t0));
        if (!(tol > T(0))) throw invalid_argument(detail::message("sampled forcing: tol = ", tol, " must be > 0"));
        const T h_min = (t1 - t0) * T(1e-10);
        std::vector<std::pair<T, T>> todo;
        constexpr int initial = 16;
        for (int i = initial - 1; i >= 0; --i)
            todo.emplace_back(t0 + (t1 - t0) * T(i) / T(initial), i + 1 == initial ? t1 : t0 + (t1 - t0) * T(i + 1) / T(initial));
        while (!todo.empty()) {
            const auto [p, q] = todo.back();
            todo.pop_back();
            panel pn = fit(f, p, q);
            if (pn.band <= tol || q - p <= h_min) {
                panels_.push_back(pn);
            } else {
                const T m = p + (q - p) / T(2);
                todo.emplace_back(m, q);
                todo.emplace_back(p, m);
            }
        }
        t_end_ = t1;
    }

    /// One panel: on [t, the next panel's t) the cubic c in (t - start), with its error band.
    struct panel {
        T t;                // panel start
        std::array<T, 4> c; // cubic in (t - start)
        T band;
    };
    /// A resampled forcing from its panels (what panel_data() and t_end() return, e.g. saved with
    /// a solution): the same forcing again. Throws invalid_argument for panels out of time order
    /// or values that are not finite.
    sampled(std::vector<panel> panels, T t_end) : panels_(std::move(panels)), t_end_(t_end) {
        if (panels_.empty()) throw invalid_argument("sampled forcing: no panels");
        for (std::size_t i = 0; i < panels_.size(); ++i) {
            const panel& p = panels_[i];
            bool finite = detail::is_finite(p.t) && detail::is_finite(p.band) && p.band >= T(0);
            for (T c : p.c) finite = finite && detail::is_finite(c);
            if (!finite || !((i + 1 < panels_.size() ? panels_[i + 1].t : t_end_) > p.t))
                throw invalid_argument(detail::message("sampled forcing: panel ", i, " (t = ", p.t, ", band = ", p.band,
                                                       ") is not finite or not before the next panel / t_end = ", t_end_));
        }
    }
    [[nodiscard]] const std::vector<panel>& panel_data() const noexcept { return panels_; }
    [[nodiscard]] T t_end() const noexcept { return t_end_; }

    [[nodiscard]] T operator()(T t) const noexcept {
        const panel& p = at(t);
        return horner(p.c, t - p.t);
    }
    /// One panel as a model of its own (the engine works on it between two breaks).
    struct piece {
        using scalar_type = T;
        T t0;
        std::array<T, 4> c;
        T width_band;
        [[nodiscard]] T operator()(T t) const noexcept { return horner(c, t - t0); }
        [[nodiscard]] T response(T a, T tk, T tau) const { return cubic_response(c, t0, a, tk, tau); }
        [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept { return cubic_range(c, t0, t1, t2); }
        [[nodiscard]] T next_break(T) const noexcept { return detail::infinity<T>; }
        [[nodiscard]] T band(T) const noexcept { return width_band; }
    };
    [[nodiscard]] piece local(T t) const noexcept {
        const panel& p = at(t);
        return {p.t, p.c, p.band};
    }

    [[nodiscard]] T response(T a, T tk, T tau) const {
        const panel& p = at(tk);
        return cubic_response(p.c, p.t, a, tk, tau);
    }
    static T cubic_response(const std::array<T, 4>& pc, T pt, T a, T tk, T tau) {
        const struct { T t; const std::array<T, 4>& c; } p{pt, pc};
        // Taylor-shift the cubic from the panel start to tk, then convolve monomial by monomial.
        const T x = tk - p.t;
        const std::array<T, 4> c = {horner(p.c, x), p.c[1] + x * (T(2) * p.c[2] + T(3) * x * p.c[3]), p.c[2] + T(3) * x * p.c[3], p.c[3]};
        T r = T(0);
        detail::monomial_convolutions(a, tau, 3, [&](int n, T in) { r += c[static_cast<std::size_t>(n)] * in; });
        return r;
    }
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept {
        const panel& p = at(t1);
        return cubic_range(p.c, p.t, t1, t2);
    }
    static range<T> cubic_range(const std::array<T, 4>& pc, T pt, T t1, T t2) noexcept {
        using std::abs;
        const struct { T t; const std::array<T, 4>& c; } p{pt, pc};
        const range<T> x{t1 - p.t, t2 - p.t};
        range<T> v{p.c[3], p.c[3]};
        T mag = abs(p.c[3]);
        for (int k = 2; k >= 0; --k) {
            v = v * x + p.c[static_cast<std::size_t>(k)];
            mag = mag * std::max(abs(x.lo), abs(x.hi)) + abs(p.c[static_cast<std::size_t>(k)]);
        }
        return widen(v, numeric::rounding::sampled_range<T> * mag);
    }
    [[nodiscard]] T next_break(T t) const noexcept {
        auto it = std::upper_bound(panels_.begin(), panels_.end(), t, [](T v, const panel& p) { return v < p.t; });
        return it == panels_.end() ? detail::infinity<T> : it->t;
    }
    [[nodiscard]] T band(T t) const noexcept { return at(t).band; }
    [[nodiscard]] std::size_t panels() const noexcept { return panels_.size(); }
    [[nodiscard]] T max_band() const noexcept {
        T m = T(0);
        for (const auto& p : panels_) m = std::max(m, p.band);
        return m;
    }
    void validate() const {}

private:
    static T horner(const std::array<T, 4>& c, T x) noexcept { return ((c[3] * x + c[2]) * x + c[1]) * x + c[0]; }

    template <class F>
    static T sample(const F& f, T t) {
        const T v = T(f(t));
        if (!detail::is_finite(v)) throw forcing_error(detail::message("the forcing returned ", v, " at t = ", t));
        return v;
    }

    template <class F>
    static panel fit(const F& f, T p, T q) {
        using std::abs;
        const T h = q - p;
        const std::array<T, 4> s = {T(0), h / T(3), T(2) * h / T(3), h};
        std::array<T, 4> y{};
        for (std::size_t i = 0; i < 4; ++i) y[i] = sample(f, p + s[i]);
        // Newton divided differences, then expand to monomials in (t - p).
        const T d1a = (y[1] - y[0]) / (s[1] - s[0]), d1b = (y[2] - y[1]) / (s[2] - s[1]), d1c = (y[3] - y[2]) / (s[3] - s[2]);
        const T d2a = (d1b - d1a) / (s[2] - s[0]), d2b = (d1c - d1b) / (s[3] - s[1]);
        const T d3 = (d2b - d2a) / (s[3] - s[0]);
        // y0 + d1a x + d2a x (x - s1) + d3 x (x - s1)(x - s2)
        std::array<T, 4> c = {y[0], d1a - d2a * s[1] + d3 * s[1] * s[2], d2a - d3 * (s[1] + s[2]), d3};
        T err = T(0), lo = y[0], hi = y[0], mag = T(0);
        for (T frac : {T(1) / T(6), T(1) / T(2), T(5) / T(6)}) {
            const T v = sample(f, p + frac * h);
            err = std::max(err, abs(v - horner(c, frac * h)));
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        for (T v : y) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            mag = std::max(mag, abs(v));
        }
        T band = T(2) * err + numeric::rounding::sampled_band<T> * mag;
        // A panel whose checks disagree wildly (a jump) keeps the whole spread of its samples.
        if (err > T(0.25) * (hi - lo) && hi > lo) band = std::max(band, T(2) * (hi - lo) + T(2) * err);
        return {p, c, band};
    }

    [[nodiscard]] const panel& at(T t) const noexcept {
        auto it = std::upper_bound(panels_.begin(), panels_.end(), t, [](T v, const panel& p) { return v < p.t; });
        return it == panels_.begin() ? panels_.front() : *(it - 1);
    }

    std::vector<panel> panels_;
    T t_end_{};
};

} // namespace sectan::forcing

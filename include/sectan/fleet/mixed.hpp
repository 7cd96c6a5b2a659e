// sectan::mixed_fleet: N ships of *different* hulls R_i = d_i y^l (one shared l > 1) stepped as one
// fleet of a single normalised hull.
//
//   sectan::mixed_fleet<double> f(d /* Eigen array, one per ship */, 2.0, y0, o);
//   f.step(dt, thrust_over_mass);  // as sectan::fleet
//   f.lower(), f.upper()           // Eigen arrays, y units
//
// With y = c z, c = d^(-1/(l-1)), every hull becomes z' + z^l = F/c, so one sectan::fleet over
// power_law{1, l} (one partition, pass 1 for all ships) steps them all. The partition's width_tol
// is the finest any ship needs, min_i width_tol / c_i, so every ship's y bracket meets width_tol
// (the ships with larger c get narrower brackets than they need; split such fleets by c).
//
// The map is rounded, so it is not exact: c is a rounded pow, F/c and y0/c are rounded, and
// kappa = d c^(l-1) is 1 only up to a few ulps. The true z therefore solves z' = G - z^l + p with
// G the rounded F/c and |p| <= eps = hull_map |G| + delta |z|^l, delta >= |kappa - 1|. Where z^l
// is increasing (z >= 0, or any z for odd l), two solutions of z' = G - z^l never move apart, so p
// moves the true z at most eps dt per step from one the fleet brackets: an allowance A in z (one
// for all ships, from maxima over them; it starts at the rounding of y0/c) grows by eps dt a step
// (for even l with a bound below 0, also by the Gronwall factor of z^l's one-sided Lipschitz
// constant), and the brackets in y are c (z_lo - A) and c (z_hi + A), rounded outward. |z|^l over
// a step is bounded by the bracket's ends (the true speed is monotone under constant forcing)
// without a pow (integer powers of the bound M, floor(l) below 1, ceil(l) above).
// docs/method.md, "Rounding pads" [hull-map], has the argument in full.
#pragma once

#include <sectan/engine/checks.hpp>
#include <sectan/fleet.hpp>
#include <sectan/fleet/detail/pass.hpp>
#include <sectan/numeric/rounding.hpp>
#include <sectan/options.hpp>
#include <sectan/resistance.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sectan {

template <class T>
class mixed_fleet {
    using array = Eigen::Array<T, Eigen::Dynamic, 1>;
    using inner_type = fleet<T, power_law<T>>;

public:
    /// Ships i = 0..N-1 with R_i = d(i) y^l at y0(i) (>= 0) at time t0. options: width_tol (the
    /// ships' y tolerance), horizon and the safety limits as for fleet; no edges, no anchor.
    mixed_fleet(const array& d, T l, const array& y0, const options& o = {}, T t0 = T(0), fleet_layout layout = fleet_layout::automatic)
        : inner_(make_inner(d, l, y0, o, t0, layout)) {}
    /// The same from one power_law per ship, which must all have the same l.
    mixed_fleet(const std::vector<power_law<T>>& hulls, const array& y0, const options& o = {}, T t0 = T(0),
                fleet_layout layout = fleet_layout::automatic)
        : mixed_fleet(coefficients(hulls), shared_exponent(hulls), y0, o, t0, layout) {}

    /// Advances every ship by dt with its forcing F (per unit mass) held over the step. Bad input
    /// (dt, a forcing that is not finite or whose F/c overflows) throws before any ship moves.
    void step(T dt, const array& force) {
        detail::require_step(dt);
        const Eigen::Index n = size();
        if (force.size() != n)
            throw invalid_argument(detail::message("mixed_fleet::step: ", force.size(), " forcing values for ", n, " ships"));
        // G = F (1/c); a forcing that is not finite, or whose G is not, is refused before any ship moves.
        g_ = force * r_;
        if (!detail::all_finite(g_.data(), static_cast<int>(n)))
            for (Eigen::Index i = 0; i < n; ++i)
                if (!detail::is_finite(g_(i)))
                    throw invalid_argument(detail::message("mixed_fleet::step: force(", i, ") = ", force(i), " at t = ", time(),
                                                           detail::is_finite(force(i)) ? ": F/c overflows" : " is not finite"));
        const T g_max = g_.maxCoeff(), g_min = g_.minCoeff(); // g_ is still in the cache
        // Speeds below 0 only after a negative forcing: then (integer l) the bracket's lowest
        // value before and after the step bounds how far below 0 anything goes.
        const bool below = integer_l_ && (astern_ || g_min < T(0));
        const T lo_start = below ? inner_.lower().minCoeff() : T(0);
        inner_.step(dt, g_);
        astern_ = astern_ || g_min < T(0);
        grow_allowance(dt, std::max(g_max, -g_min), g_max, below ? std::min(lo_start, inner_.lower().minCoeff()) : T(0), below);
    }

    [[nodiscard]] T time() const noexcept { return inner_.time(); }
    /// The bounds in y, c (z_lo - A) and c (z_hi + A) rounded outward.
    [[nodiscard]] array lower() const {
        const array y = c_ * (inner_.lower() - a_);
        return y - (pad * y.abs() + std::numeric_limits<T>::min());
    }
    [[nodiscard]] array upper() const {
        const array y = c_ * (inner_.upper() + a_);
        return y + (pad * y.abs() + std::numeric_limits<T>::min());
    }
    [[nodiscard]] array mid() const { return (lower() + upper()) / T(2); }
    [[nodiscard]] array width() const { return upper() - lower(); }
    [[nodiscard]] Eigen::Index size() const noexcept { return inner_.size(); }
    /// c_i = d_i^(-1/(l-1)) as rounded (y = c z), and the allowance A in z (one for all ships).
    [[nodiscard]] const array& scale() const noexcept { return c_; }
    [[nodiscard]] T allowance() const noexcept { return a_; }
    /// The normalised fleet's width_tol: min_i width_tol / c_i.
    [[nodiscard]] T normalised_width_tol() const noexcept { return tol_z_; }
    /// The one-hull fleet in z (its layout, intervals, slow_last_step, ...).
    [[nodiscard]] const inner_type& normalised() const noexcept { return inner_; }
    /// Creates the cells covering y in [y_lo, y_hi] for every ship now (no allocation inside).
    void prebuild(T y_lo, T y_hi) {
        const T z_lo = y_lo >= T(0) ? y_lo * r_.minCoeff() : y_lo * r_.maxCoeff();
        const T z_hi = y_hi >= T(0) ? y_hi * r_.maxCoeff() : y_hi * r_.minCoeff();
        inner_.prebuild(z_lo * (T(1) + pad) - std::numeric_limits<T>::min(), z_hi * (T(1) + pad));
    }
    [[nodiscard]] std::size_t intervals() const noexcept { return inner_.intervals(); }

private:
    static inline const T pad = numeric::rounding::hull_map<T>;

    static array coefficients(const std::vector<power_law<T>>& hulls) {
        array d(static_cast<Eigen::Index>(hulls.size()));
        for (std::size_t i = 0; i < hulls.size(); ++i) d(static_cast<Eigen::Index>(i)) = hulls[i].d;
        return d;
    }
    static T shared_exponent(const std::vector<power_law<T>>& hulls) {
        if (hulls.empty()) throw invalid_argument("mixed_fleet: no hulls");
        for (std::size_t i = 1; i < hulls.size(); ++i)
            if (!(hulls[i].l == hulls[0].l))
                throw invalid_argument(detail::message("mixed_fleet: hull ", i, " has l = ", hulls[i].l, " but hull 0 has l = ", hulls[0].l,
                                                       ": a mixed-hull fleet needs one shared exponent"));
        return hulls[0].l;
    }

    /// Checks the input, computes c, 1/c, delta and the start allowance, and builds the fleet in z.
    inner_type make_inner(const array& d, T l, const array& y0, const options& o, T t0, fleet_layout layout) {
        using std::abs;
        using std::ceil;
        using std::floor;
        using std::pow;
        const Eigen::Index n = d.size();
        if (n == 0) throw invalid_argument("mixed_fleet: no ships (d is empty)");
        if (y0.size() != n) throw invalid_argument(detail::message("mixed_fleet: ", y0.size(), " start values y0 for ", n, " hulls d"));
        if (!detail::is_finite(l) || !(l > T(1)) || l > T(16))
            throw invalid_argument(detail::message("mixed_fleet: l = ", l, ": the normalisation needs one finite exponent 1 < l <= 16"));
        if (!o.edges.empty()) throw invalid_argument("mixed_fleet: explicit edges are not supported (set width_tol)");
        if (o.anchor) throw invalid_argument("mixed_fleet: options.anchor is not supported (the partition starts at ship 0)");
        for (Eigen::Index i = 0; i < n; ++i) {
            if (!detail::is_finite(d(i)) || !(d(i) > T(0)))
                throw invalid_argument(detail::message("mixed_fleet: d(", i, ") = ", d(i), ": every hull's coefficient must be finite and > 0"));
            if (!detail::is_finite(y0(i)) || !(y0(i) >= T(0)))
                throw invalid_argument(detail::message("mixed_fleet: y0(", i, ") = ", y0(i), ": start speeds must be finite and >= 0"));
        }
        l_ = l;
        m_lo_ = static_cast<int>(floor(l));
        m_hi_ = static_cast<int>(ceil(l));
        integer_l_ = m_lo_ == m_hi_;
        even_l_ = integer_l_ && m_lo_ % 2 == 0;
        c_.resize(n);
        r_.resize(n);
        delta_ = T(0);
        const T e = T(-1) / (l - T(1));
        for (Eigen::Index i = 0; i < n; ++i) {
            c_(i) = pow(d(i), e);
            r_(i) = T(1) / c_(i);
            if (!detail::is_finite(c_(i)) || !detail::is_finite(r_(i)) || !(c_(i) > T(0)) || !(r_(i) > T(0)))
                throw invalid_argument(detail::message("mixed_fleet: d(", i, ") = ", d(i), ": its scale d^(-1/(l-1)) = ", c_(i), " is not representable"));
            const T kappa = d(i) * pow(c_(i), l - T(1)); // l - 1 is exact for 1 < l <= 16
            delta_ = std::max(delta_, abs(kappa - T(1)) * (T(1) + pad) + numeric::rounding::hull_scale<T>);
        }
        const T tol = T(o.width_tol.value_or(1e-6));
        tol_z_ = tol * r_.minCoeff() * (T(1) - pad);
        if (!(tol_z_ > T(0)) || !detail::is_finite(tol_z_))
            throw invalid_argument(detail::message("mixed_fleet: width_tol = ", tol, " divided by the largest scale c = ", c_.maxCoeff(),
                                                   " is not a usable tolerance"));
        const array z0 = y0 * r_;
        a_ = pad * z0.maxCoeff() + std::numeric_limits<T>::min(); // >= |z0 - y0/c| (z0 >= 0)
        z_top_ = z0.maxCoeff();
        options oz = o;
        oz.width_tol = static_cast<double>(tol_z_);
        g_.resize(n);
        return inner_type(power_law<T>{T(1), l}, z0, oz, t0, layout);
    }

    /// A := (A + eps dt) f with eps = hull_map max|G| + delta max|z|^l over the step and every
    /// ship, f = e^(L dt) <= 1 + 2 L dt with L = l N^(l-1) the one-sided Lipschitz constant of
    /// -z^l where speeds reach N below 0 (even l only; z^l is increasing elsewhere). max |z|
    /// comes without a pass over the ships: every true speed stays below the largest start or the
    /// largest equilibrium (g_max / kappa)^(1/l) seen (z_top_), and (after a negative forcing) above
    /// the bracket's lowest value minus A, so one allowance serves all ships (see the header).
    void grow_allowance(T dt, T g_abs, T g_max, T lo_min, bool below) {
        using std::pow;
        const T grow = T(1) + pad;
        if (g_max > T(0)) { // pow within a few ulps, 1/l rounded (x^(1/l) moves by |ln x| ulps of it)
            using std::abs;
            using std::log;
            const T x = g_max * grow / (T(1) - delta_);
            z_top_ = std::max(z_top_, pow(x, T(1) / l_) * (T(1) + T(8) * pad * (T(1) + abs(log(x)))));
        }
        // How far below 0 the true speeds or the fleet's solutions may be (see the header).
        const T reach = below ? std::max(T(0), -lo_min) + a_ : T(2) * a_;
        const T base = std::max(z_top_, reach) + a_;
        const T slack = dt * (pad * g_abs + delta_) * T(2) + std::numeric_limits<T>::min();
        const T mm = base * (T(1) + T(0x1p-20)) + slack; // > the true max |z| over the step (checked below)
        T p = T(1);                                       // mm^(floor(l) - 1)
        for (int k = 1; k < m_lo_; ++k) p *= mm;
        T pl = p * mm; // max |z|^l <= mm^ceil(l) above 1, mm^floor(l) below
        if (!integer_l_ && mm >= T(1)) pl *= mm;
        const T eps = (pad * g_abs + delta_ * pl * (T(1) + T(m_hi_ + 2) * pad)) * grow;
        const T step = dt * eps;
        bool ok = step < base * T(0x1p-20) + slack;
        T next = (a_ + step) * grow;
        if (even_l_) {
            const T n_below = (below ? std::max(T(0), -lo_min) : T(0)) + T(4) * next;
            T q = T(1); // n_below^(l-1)
            for (int k = 1; k < m_lo_; ++k) q *= n_below;
            const T ldt = l_ * q * dt * grow * grow;
            ok &= ldt <= T(1);
            next = next * (T(1) + T(2) * ldt) * grow * grow;
        }
        if (!ok)
            throw solver_error(detail::message("mixed_fleet: at t = ", time(), " a normalised speed reaches |z| = ", base,
                                               ": too large for the rounding allowance (the mixed-hull mode is for ships going "
                                               "ahead; use a stepper with signed_power_law astern)"));
        a_ = next;
    }

    // Set by make_inner (declared first: initialised before inner_).
    T l_ = T(2), delta_ = T(0), tol_z_ = T(0);
    int m_lo_ = 2, m_hi_ = 2;
    bool integer_l_ = true, even_l_ = true;
    array c_, r_;     // c_i and 1/c_i as rounded
    T a_ = T(0);      // the allowance in z, for every ship
    T z_top_ = T(0);      // above every true z so far: the largest z0 or equilibrium of a forcing
    bool astern_ = false; // a negative forcing has been seen
    array g_;         // scratch: the forcing in z
    inner_type inner_;
};

} // namespace sectan

// sectan::detail: a certified bound on max_t (upper(t) - lower(t)).
//
// Between two consecutive events of either bound, w = Y - y obeys w' = -alpha*w + k(t) with
// alpha and k known from the two active lines (the forcing cancels when both bounds move):
//   both moving:        alpha = a_U, k = (b_L - B_U + bands) + (a_L - a_U) * y(t)
//   upper held at c:    alpha = a_L, k = a_L*c - g_L(t)
//   lower held at c:    alpha = a_U, k = g_U(t) - a_U*c
// With k <= k_max on the slab, w stays below the monotone solution of z' = -alpha*z + k_max from
// w(t_a) (comparison theorem), so max(w(t_a), z(t_b)) bounds w on the slab. Slabs whose bound is
// loose are bisected.
//
// Riccati order (a segment with quad != 0, piecewise-constant forcing): each bound's field is
// y' = G - c y^2 - a y (c = 0 for a line), so with sigma = c_U (Y + y) + a_U,
//   w' = (G_U - G_L) - (c_U - c_L) y^2 - (a_U - a_L) y - sigma w,
// and sigma >= sigma_min, k <= k_max over the slab's enclosures of y and Y bound w as above
// (k_max floored at 0 so the comparison solution stays >= 0, where sigma w >= sigma_min w).
// Both bounds are monotone on a slab (autonomous flows), so max(Y) - min(y) from the ends bounds
// w too; the smaller of the two is used. A reported value is within twice its segment's
// allowance of the exact flow, which is added.
#pragma once

#include <sectan/engine/tracker.hpp>

#include <cmath>
#include <type_traits>
#include <vector>

namespace sectan::detail {

template <class T, class R, class F>
class width_certifier {
public:
    width_certifier(const F& f, const std::vector<segment<T>>& lower, const std::vector<segment<T>>& upper) : f_(f), lo_(lower), hi_(upper) {}

    /// The certified maximum width; stops refining a slab once it is below `enough`.
    [[nodiscard]] T max_width(T enough, int max_depth) const {
        T worst = T(0);
        std::size_t i = 0, j = 0;
        // Consecutive slabs share an end: the segment that goes on through it is evaluated there once.
        memo ml, mu;
        while (i < lo_.size() && j < hi_.size()) {
            const segment<T>& l = lo_[i];
            const segment<T>& u = hi_[j];
            const T ta = std::max(l.t_start, u.t_start), tb = std::min(l.t_end, u.t_end);
            if (tb > ta) {
                const T la = ml.get(*this, l, bound::lower, ta), ua = mu.get(*this, u, bound::upper, ta);
                const T lb = ml.get(*this, l, bound::lower, tb), ub = mu.get(*this, u, bound::upper, tb);
                worst = std::max(worst, bound_on(l, u, ta, tb, la, lb, ua - la, ub - lb, enough, max_depth));
            }
            if (l.t_end <= u.t_end) ++i;
            else ++j;
        }
        return worst;
    }

private:
    [[nodiscard]] T value(const segment<T>& s, bound b, T t) const { return segment_value(s, f_, b, t); }
    struct memo {
        const segment<T>* s = nullptr;
        T t = T(0), v = T(0);
        T get(const width_certifier& c, const segment<T>& seg, bound b, T at) {
            if (s != &seg || !(t == at)) {
                s = &seg;
                t = at;
                v = c.value(seg, b, at);
            }
            return v;
        }
    };

    /// Enclosure of a moving segment's values on [t1, t2] (see tracker.hpp for why it holds).
    [[nodiscard]] range<T> enclose(const segment<T>& s, T y1, T y2, T t1, T t2, T shift) const {
        const T dt = t2 - t1, a = s.slope;
        const range<T> g = f_.range_on(t1, t2) + shift;
        const auto [e, i0] = decay_and_integral(a, dt);
        return {std::min({y1, y2, y1 * e + g.lo * i0}), std::max({y1, y2, y1 * e + g.hi * i0})};
    }

    /// A bound's field y' = G - c y^2 - a y on the slab: G and c (a = s.slope); a held bound has none.
    struct field {
        T g, c;
    };
    [[nodiscard]] field field_of(const segment<T>& s, bound b, T t) const {
        const T sg = b == bound::lower ? T(-1) : T(1);
        if (s.quad != T(0)) {
            if constexpr (PiecewiseConstantForcing<F, T> && std::is_floating_point_v<T>)
                return {riccati_flow_of(s.quad, s.slope, s.intercept, T(f_.piece_value(s.t_start)), T(f_.band(s.t_start)), sg).g, s.quad};
        }
        return {T(f_(t)) + sg * T(f_.band(s.t_start)) - s.intercept, T(0)};
    }
    /// The Riccati order's slab bound (see the file comment); the forcing is constant on the slab.
    [[nodiscard]] T riccati_bound(const segment<T>& l, const segment<T>& u, T ta, T tb, T la, T lb, T wa, T wb) const {
        using std::abs;
        const T ua = la + wa, ub = lb + wb;
        const T rl = T(2) * l.rounding, ru = T(2) * u.rounding;
        const T ylo = std::min(la, lb), yhi = std::max(la, lb) + rl, Ylo = std::min(ua, ub) - ru, Yhi = std::max(ua, ub);
        T b = Yhi - ylo + rl + ru;
        if (l.kind == motion::moving && u.kind == motion::moving) {
            const field fl = field_of(l, bound::lower, ta), fu = field_of(u, bound::upper, ta);
            const T sigma = u.slope + (fu.c >= T(0) ? fu.c * (Ylo + ylo) : fu.c * (Yhi + yhi));
            const T dc = fu.c - fl.c, da = u.slope - l.slope, dg = fu.g - fl.g;
            auto k = [&](T y) { return dg - (dc * y + da) * y; };
            T kmax = std::max(k(ylo), k(yhi));
            if (dc > T(0)) {
                const T yv = -da / (T(2) * dc);
                if (yv > ylo && yv < yhi) kmax = std::max(kmax, k(yv));
            }
            const T ym = std::max(abs(ylo), abs(yhi));
            kmax += rounding::width<T> * (abs(fu.g) + abs(fl.g) + (abs(fu.c) + abs(fl.c)) * ym * ym + (abs(u.slope) + abs(l.slope)) * ym);
            const auto [e, i0] = decay_and_integral(sigma, tb - ta);
            const T z = wa * e + std::max(kmax, T(0)) * i0;
            b = std::min(b, std::max({wa, wb, z}) + rl + ru);
            b += rounding::width<T> * abs(z);
        }
        return b + rounding::width<T> * (abs(wa) + abs(la) + abs(lb) + abs(ua) + abs(ub));
    }

    /// la, lb: the lower bound at ta, tb; wa, wb: the width there.
    [[nodiscard]] T bound_on(const segment<T>& l, const segment<T>& u, T ta, T tb, T la, T lb, T wa, T wb, T enough, int depth) const {
        using std::abs;
        if (l.quad != T(0) || u.quad != T(0)) {
            const T b = riccati_bound(l, u, ta, tb, la, lb, wa, wb);
            if (b <= enough || depth <= 0 || b <= std::max(wa, wb) * T(1.001)) return b;
            const T m = ta + (tb - ta) / T(2);
            if (!(m > ta && m < tb)) return b;
            const T l_m = value(l, bound::lower, m), w_m = value(u, bound::upper, m) - l_m;
            return std::max(bound_on(l, u, ta, m, la, l_m, wa, w_m, enough, depth - 1), bound_on(l, u, m, tb, l_m, lb, w_m, wb, enough, depth - 1));
        }
        const T band_l = T(f_.band(l.t_start)), band_u = T(f_.band(u.t_start));
        const T shift_l = -band_l - l.intercept, shift_u = band_u - u.intercept;
        T alpha = T(0), kmax = T(0);
        const bool lm = l.kind == motion::moving, um = u.kind == motion::moving;
        if (lm && um) {
            alpha = u.slope;
            kmax = shift_u - shift_l;
            // Both bounds in one cell have parallel lines (c = 0): k is constant, no enclosure of y.
            if (const T c = l.slope - u.slope; c != T(0)) {
                const range<T> y = enclose(l, la, lb, ta, tb, shift_l);
                kmax += std::max(c * y.lo, c * y.hi);
            }
        } else if (lm) { // upper held at u.y_start
            alpha = l.slope;
            kmax = l.slope * u.y_start - (f_.range_on(ta, tb).lo + shift_l);
        } else if (um) { // lower held at l.y_start
            alpha = u.slope;
            kmax = f_.range_on(ta, tb).hi + shift_u - u.slope * l.y_start;
        }
        const T dt = tb - ta;
        const auto [ea, ia] = decay_and_integral(alpha, dt);
        const T z = wa * ea + kmax * ia;
        T b = std::max({wa, wb, z});
        // Rounding of this bound itself, relative to the values whose difference it is.
        b += rounding::width<T> * (abs(wa) + abs(z) + abs(la) + abs(lb) + abs(la + wa) + abs(lb + wb));
        if (b <= enough || depth <= 0 || b <= std::max(wa, wb) * T(1.001)) return b;
        const T m = ta + dt / T(2);
        if (!(m > ta && m < tb)) return b;
        const T l_m = value(l, bound::lower, m), w_m = value(u, bound::upper, m) - l_m;
        return std::max(bound_on(l, u, ta, m, la, l_m, wa, w_m, enough, depth - 1), bound_on(l, u, m, tb, l_m, lb, w_m, wb, enough, depth - 1));
    }

    const F& f_;
    const std::vector<segment<T>>& lo_;
    const std::vector<segment<T>>& hi_;
};

} // namespace sectan::detail

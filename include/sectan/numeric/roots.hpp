// sectan::numeric: root finders that never leave their bracket.
#pragma once

#include <sectan/numeric/rounding.hpp>

#include <algorithm>
#include <cmath>

namespace sectan::numeric {
/// Illinois (modified regula falsi) on a bracketing interval [t1, t2] with h(t1), h(t2) of
/// opposite signs (or one zero). Returns a point where |h| <= htol or the bracket is a few ulps
/// wide; always stays inside the bracket, so it cannot diverge.
template <class T, class H>
[[nodiscard]] inline T bracketed_root(H&& h, T t1, T h1, T t2, T h2, T htol) {
    using std::abs;
    if (abs(h1) <= htol) return t1;
    if (abs(h2) <= htol) return t2;
    int side = 0;
    for (int it = 0; it < 200; ++it) {
        T t = (t1 * h2 - t2 * h1) / (h2 - h1);
        const T width = t2 - t1;
        if (!(t > t1 && t < t2) || it % 8 == 7) t = t1 + width / T(2); // guard and force progress
        if (width <= rounding::root_bracket<T> * std::max(abs(t1), abs(t2))) break;
        const T ht = h(t);
        if (abs(ht) <= htol) return t;
        if ((ht < T(0)) == (h1 < T(0))) {
            t1 = t;
            h1 = ht;
            if (side == -1) h2 /= T(2);
            side = -1;
        } else {
            t2 = t;
            h2 = ht;
            if (side == 1) h1 /= T(2);
            side = 1;
        }
    }
    return abs(h1) <= abs(h2) ? t1 : t2;
}

/// Safeguarded Newton on a bracketing interval: Newton steps from the best end while they stay
/// inside the bracket and shrink |h|, bisection otherwise. dh(t) is h'(t).
template <class T, class H, class DH>
[[nodiscard]] inline T newton_root(H&& h, DH&& dh, T t1, T h1, T t2, T h2, T htol) {
    using std::abs;
    if (abs(h1) <= htol) return t1;
    if (abs(h2) <= htol) return t2;
    T t = abs(h1) < abs(h2) ? t1 : t2;
    T ht = abs(h1) < abs(h2) ? h1 : h2;
    for (int it = 0; it < 100; ++it) {
        const T d = dh(t);
        T next = d != T(0) ? t - ht / d : t1 + (t2 - t1) / T(2);
        if (!(next > t1 && next < t2)) next = t1 + (t2 - t1) / T(2);
        const T hn = h(next);
        if (abs(hn) <= htol) return next;
        if ((hn < T(0)) == (h1 < T(0))) {
            t1 = next;
            h1 = hn;
        } else {
            t2 = next;
            h2 = hn;
        }
        if (abs(hn) > abs(ht) / T(2)) { // slow progress: bisect once
            const T m = t1 + (t2 - t1) / T(2);
            if (!(m > t1 && m < t2)) break;
            const T hm = h(m);
            if (abs(hm) <= htol) return m;
            if ((hm < T(0)) == (h1 < T(0))) {
                t1 = m;
                h1 = hm;
            } else {
                t2 = m;
                h2 = hm;
            }
            t = abs(h1) < abs(h2) ? t1 : t2;
            ht = abs(h1) < abs(h2) ? h1 : h2;
        } else {
            t = next;
            ht = hn;
        }
        if (t2 - t1 <= rounding::root_bracket<T> * std::max(abs(t1), abs(t2))) break;
    }
    return abs(h1) <= abs(h2) ? t1 : t2;
}

} // namespace sectan::numeric

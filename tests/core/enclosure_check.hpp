// The check the forcing tests make of an enclosure (range_on, forcing_derivative_on): it
// contains the function's values at `samples + 1` evenly spaced times of [t1, t2], and it is not
// absurdly wider than their hull (interval Horner of a polynomial may overestimate, but not by
// orders of magnitude on these windows). Values are compared in the function's own type, so a
// long double truth checks a double enclosure exactly.
#pragma once

#include "sectan_catch.hpp"

#include <sectan/numeric/range.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

template <class Fn>
void check_encloses(const std::string& what, const sectan::range<double>& r, Fn value, double t1, double t2, int samples) {
    using V = std::invoke_result_t<Fn, double>;
    V lo = value(t1), hi = value(t1);
    for (int i = 0; i <= samples; ++i) {
        const double t = t1 + (t2 - t1) * i / samples;
        const V v = value(t);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        INFO(what << ": t = " << t << " value " << double(v) << " enclosure [" << r.lo << ", " << r.hi << "]");
        REQUIRE(V(r.lo) <= v);
        REQUIRE(v <= V(r.hi));
    }
    INFO(what << " on [" << t1 << ", " << t2 << "]: enclosure [" << r.lo << ", " << r.hi << "], sampled hull [" << double(lo) << ", "
              << double(hi) << "]");
    CHECK(V(r.hi - r.lo) <= 4 * (hi - lo) + V(1) / V(1e9) * (1 + std::abs(hi)));
}

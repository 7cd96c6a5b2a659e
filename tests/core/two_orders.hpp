// Two engines whose partitions are grown from the same seat (y = 3, moving up) in opposite
// orders: one up to 9 then down to 0, the other down first. A partition that depends only on
// its seat and options holds the same cells in both (the path-independence tests).
#pragma once

#include <sectan/sectan.hpp>

#include <utility>

template <class R>
[[nodiscard]] auto engines_grown_both_ways(const R& r, const sectan::options& o, bool riccati) {
    auto a = sectan::detail::make_engine<double>(r, o, 100.0, 0, riccati);
    auto b = sectan::detail::make_engine<double>(r, o, 100.0, 0, riccati);
    (void)a.start(3.0, 1.0);
    (void)b.start(3.0, 1.0);
    (void)a.locate(9.0);
    (void)a.locate(0.0);
    (void)b.locate(0.0);
    (void)b.locate(9.0);
    return std::pair{std::move(a), std::move(b)};
}

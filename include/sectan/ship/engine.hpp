// sectan::ship: engine orders (telegraph levels) and the thrust they produce, as forcing.
//
//   sectan::ship::engine_orders<> orders{{0.0, 600.0}, {2.0e6, 0.0}};  // full ahead, stop at 10 min
//   orders.time_constant = 30.0;                                       // engine response, s
//   sectan::ship::engine_forcing<> f(orders, 1.0);                     // thrust in N (scale 1)
//
// Without a response (time_constant 0) the thrust is piecewise constant. With a first-order
// response T_eff' = (T_cmd - T_eff) / tau the effective thrust on the piece after an order given
// at t_i is T_cmd,i + (T_eff(t_i) - T_cmd,i) exp(-(t - t_i) / tau): a constant plus an
// exponential relaxation, continuous at every order. Each piece keeps its own local time
// t - t_i, so nothing overflows however long the run (an absolute exp(t / tau) would).
#pragma once

#include <sectan/error.hpp>
#include <sectan/forcing.hpp>
#include <sectan/numeric/rounding.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace sectan::ship {

/// Telegraph levels ahead. Going astern needs a resistance defined for u < 0 (signed_power_law).
enum class telegraph { stop, dead_slow_ahead, slow_ahead, half_ahead, full_ahead };

/// Thrust as a fraction of full-ahead thrust. Propeller thrust at a given advance ratio scales
/// with rpm^2; the rpm fractions 0.40/0.55/0.75/1.0 are typical bridge-card values (an estimate,
/// not data of a particular ship: read them from the ship's manoeuvring booklet when known).
[[nodiscard]] constexpr double thrust_fraction(telegraph level) noexcept {
    switch (level) {
    case telegraph::stop: return 0.0;
    case telegraph::dead_slow_ahead: return 0.40 * 0.40;
    case telegraph::slow_ahead: return 0.55 * 0.55;
    case telegraph::half_ahead: return 0.75 * 0.75;
    case telegraph::full_ahead: return 1.0;
    }
    return 0.0;
}

/// Engine orders: from times[i] on, thrust[i] is commanded (N); before times[0], initial_thrust.
template <class T = double>
struct engine_orders {
    std::vector<T> times;
    std::vector<T> thrust;
    T initial_thrust = T(0);
    T time_constant = T(0); ///< first-order engine response tau in s; 0: the thrust follows at once

    void validate() const {
        using sectan::message;
        if (times.size() != thrust.size())
            throw invalid_argument(message("engine_orders: ", times.size(), " times but ", thrust.size(), " thrust values"));
        if (!numeric::is_finite(initial_thrust))
            throw invalid_argument(message("engine_orders.initial_thrust = ", initial_thrust, " must be finite"));
        if (!(time_constant >= T(0)) || !numeric::is_finite(time_constant))
            throw invalid_argument(message("engine_orders.time_constant = ", time_constant, " must be finite and >= 0"));
        for (std::size_t i = 0; i < times.size(); ++i) {
            if (!numeric::is_finite(times[i]) || !numeric::is_finite(thrust[i]))
                throw invalid_argument(message("engine_orders: order ", i, " (t = ", times[i], ", thrust = ", thrust[i], ") is not finite"));
            if (i > 0 && !(times[i] > times[i - 1]))
                throw invalid_argument(message("engine_orders: order ", i, " at t = ", times[i], " is not after order ", i - 1,
                                               " at t = ", times[i - 1], " (times must be strictly increasing)"));
        }
    }
};

/// F(t) = level + excess * exp(-rate (t - start)): one piece of a lagged thrust, with no breaks
/// and no storage, so a stepper can advance under it without allocating.
template <class T = double>
struct relaxing_forcing {
    using scalar_type = T;
    T level = T(0);
    T excess = T(0);
    T start = T(0);
    T rate = T(0); ///< 1 / tau, >= 0

    [[nodiscard]] T operator()(T t) const noexcept {
        using std::exp;
        return excess == T(0) ? level : level + excess * exp(-rate * (t - start));
    }
    /// level * I0(a, tau) + excess e^{-rate (tk + tau - start)} I0(a - rate, tau).
    [[nodiscard]] T response(T a, T tk, T tau) const {
        using std::exp;
        T r = level * numeric::decay_integral(a, tau);
        if (excess != T(0)) r += excess * exp(-rate * (tk + tau - start)) * numeric::decay_integral(a - rate, tau);
        return r;
    }
    /// Monotone in t: the values at the ends, padded for the rounding of exp.
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept {
        using std::abs;
        const T v1 = (*this)(t1), v2 = (*this)(t2);
        const T pad = numeric::rounding::monotone_range<T> * (abs(level) + abs(excess)) * (T(1) + rate * std::max(abs(t1 - start), abs(t2 - start)));
        return widen(range<T>{std::min(v1, v2), std::max(v1, v2)}, pad);
    }
    [[nodiscard]] T next_break(T) const noexcept { return numeric::infinity<T>; }
    [[nodiscard]] T band(T) const noexcept { return T(0); }
    void validate() const {
        if (!numeric::is_finite(level) || !numeric::is_finite(excess) || !numeric::is_finite(start) || !(rate >= T(0)) || !numeric::is_finite(rate))
            throw invalid_argument(message("ship::relaxing_forcing{level = ", level, ", excess = ", excess, ", start = ", start,
                                                   ", rate = ", rate, "} must be finite with rate >= 0"));
    }
};

/// The thrust of engine orders times `scale` (e.g. (1 - t_d) / m for the surge equation divided
/// by the mass) as a sectan::ForcingModel: breaks at the orders, closed-form responses.
template <class T = double>
class engine_forcing {
public:
    using scalar_type = T;

    engine_forcing(const engine_orders<T>& orders, T scale) {
        orders.validate();
        if (!numeric::is_finite(scale)) throw invalid_argument(message("engine_forcing: scale = ", scale, " must be finite"));
        const T tau = orders.time_constant;
        const T rate = tau > T(0) ? T(1) / tau : T(0);
        // Piece 0 holds the initial thrust from -inf; piece i + 1 starts at order i.
        starts_.push_back(-numeric::infinity<T>);
        pieces_.push_back({scale * orders.initial_thrust, T(0), T(0), rate});
        for (std::size_t i = 0; i < orders.times.size(); ++i) {
            const T t = orders.times[i];
            const T now = pieces_.back()(t); // effective thrust when the order is given
            const T cmd = scale * orders.thrust[i];
            starts_.push_back(t);
            pieces_.push_back({cmd, tau > T(0) ? now - cmd : T(0), t, rate});
        }
    }

    [[nodiscard]] T operator()(T t) const noexcept { return pieces_[index(t)](t); }
    [[nodiscard]] T response(T a, T tk, T tau) const { return pieces_[index(tk)].response(a, tk, tau); }
    [[nodiscard]] range<T> range_on(T t1, T t2) const noexcept { return pieces_[index(t1)].range_on(t1, t2); }
    [[nodiscard]] T next_break(T t) const noexcept {
        auto it = std::upper_bound(starts_.begin() + 1, starts_.end(), t);
        return it == starts_.end() ? numeric::infinity<T> : *it;
    }
    [[nodiscard]] T band(T) const noexcept { return T(0); }
    void validate() const {
        for (const auto& p : pieces_) p.validate();
    }
    /// The piece that holds t, as a forcing of its own (for stepping one piece at a time).
    [[nodiscard]] const relaxing_forcing<T>& piece_at(T t) const noexcept { return pieces_[index(t)]; }
    /// The same, by value: what the engine uses on the piece (no searches in its inner loops).
    [[nodiscard]] relaxing_forcing<T> local(T t) const noexcept { return pieces_[index(t)]; }

private:
    [[nodiscard]] std::size_t index(T t) const noexcept {
        auto it = std::upper_bound(starts_.begin() + 1, starts_.end(), t);
        return static_cast<std::size_t>(it - starts_.begin()) - 1;
    }
    std::vector<T> starts_;
    std::vector<relaxing_forcing<T>> pieces_;
};

} // namespace sectan::ship

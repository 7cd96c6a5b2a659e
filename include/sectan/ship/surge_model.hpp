// sectan::ship: straight-line surge of a ship, m u' + R(u) = (1 - t_d) T(t).
//
//   auto ship = sectan::ship::surge_model{3.32e8 /* kg, with added mass */,
//                                         sectan::power_law{2.7e4, 2.0} /* N */, 0.22};
//   auto sol = ship.solve(orders, /*t0*/ 0.0, /*u0*/ 0.0, /*t_end*/ 3600.0, o);  // bracket of u(t)
//   auto st = ship.make_stepper(/*u0*/ 0.0, o);                               // for a sim loop
//   st.step(0.1, ship.force_per_thrust() * thrust_now);
//
// Divided by the mass the equation is y' + R(y)/m = F(t)/m, the problem sectan::solve brackets:
// the resistance is scaled by 1/m (power_law{d/m, l}; a table's values times 1/m) and the thrust
// by (1 - t_d)/m. The mass includes the surge added mass m_x.
#pragma once

#include <sectan/error.hpp>
#include <sectan/resistance.hpp>
#include <sectan/ship/engine.hpp>
#include <sectan/ship/resistance_table.hpp>
#include <sectan/solve.hpp>
#include <sectan/stepper.hpp>

#include <cmath>
#include <utility>
#include <vector>

namespace sectan::ship {

/// k * R for the resistance models of sectan and sectan::ship (k > 0).
template <class T>
[[nodiscard]] power_law<T> scale_resistance(const power_law<T>& r, T k) {
    return {r.d * k, r.l};
}
template <class T>
[[nodiscard]] signed_power_law<T> scale_resistance(const signed_power_law<T>& r, T k) {
    return {r.d * k, r.l};
}
template <class T>
[[nodiscard]] power_sum<T> scale_resistance(const power_sum<T>& r, T k) {
    std::vector<power_term<T>> terms = r.terms();
    for (auto& t : terms) t.c *= k;
    return power_sum<T>(std::move(terms));
}
template <class T>
[[nodiscard]] resistance_table<T> scale_resistance(const resistance_table<T>& r, T k) {
    return r.scaled(k);
}

template <class R, class T = double>
class surge_model {
public:
    /// mass in kg including the surge added mass; resistance in N of speed in m/s;
    /// thrust_deduction t_d in [0, 1).
    surge_model(T mass, R resistance, T thrust_deduction = T(0))
        : mass_(mass), resistance_(std::move(resistance)), thrust_deduction_(thrust_deduction) {
        validate();
        per_mass_ = scale_resistance(resistance_, T(1) / mass_);
    }

    void validate() const {
        using sectan::message;
        if (!(mass_ > T(0)) || !numeric::is_finite(mass_))
            throw invalid_argument(message("surge_model: mass = ", mass_, " kg must be finite and > 0"));
        if (!(thrust_deduction_ >= T(0) && thrust_deduction_ < T(1)))
            throw invalid_argument(message("surge_model: thrust_deduction = ", thrust_deduction_, " must be in [0, 1)"));
        sectan::validate_model(resistance_);
    }

    [[nodiscard]] T mass() const noexcept { return mass_; }
    [[nodiscard]] T thrust_deduction() const noexcept { return thrust_deduction_; }
    [[nodiscard]] const R& resistance() const noexcept { return resistance_; }
    /// R(u) / m: the resistance of the divided equation (what solve and the stepper see).
    [[nodiscard]] const R& resistance_per_mass() const noexcept { return per_mass_; }
    /// (1 - t_d) / m: multiplies a propeller thrust in N into the forcing F of the stepper.
    [[nodiscard]] T force_per_thrust() const noexcept { return (T(1) - thrust_deduction_) / mass_; }
    /// The forcing (1 - t_d) T(t) / m of engine orders.
    [[nodiscard]] engine_forcing<T> forcing(const engine_orders<T>& orders) const { return engine_forcing<T>(orders, force_per_thrust()); }

    /// Bracket of u(t) on [t0, t_end] under the engine orders, from u(t0) = u0.
    [[nodiscard]] auto solve(const engine_orders<T>& orders, T t0, T u0, T t_end, const options& o = {}) const {
        return sectan::solve(per_mass_, forcing(orders), t0, u0, t_end, o);
    }
    /// Bracket of u(t) under a constant thrust (N).
    [[nodiscard]] auto solve(T thrust, T t0, T u0, T t_end, const options& o = {}) const {
        return sectan::solve(per_mass_, forcing::constant<T>{force_per_thrust() * thrust}, t0, u0, t_end, o);
    }
    /// A stepper at u(t0) = u0; step it with force_per_thrust() * thrust.
    [[nodiscard]] stepper<T, R> make_stepper(T u0, const options& o = {}, T t0 = T(0)) const { return stepper<T, R>(per_mass_, u0, o, t0); }

    /// The speed where the resistance balances (1 - t_d) * thrust (bisection on R).
    [[nodiscard]] T steady_speed(T thrust) const {
        const T f = (T(1) - thrust_deduction_) * thrust;
        if (!(f >= T(0)) || !numeric::is_finite(f))
            throw invalid_argument(message("surge_model::steady_speed: thrust = ", thrust, " N must be finite and >= 0"));
        if (T(resistance_.value(T(0))) >= f) return T(0);
        T lo = T(0), hi = T(1);
        for (int i = 0; i < 200 && T(resistance_.value(hi)) < f; ++i) {
            lo = hi;
            hi *= T(2);
        }
        if (!(T(resistance_.value(hi)) >= f))
            throw domain_error(message("surge_model::steady_speed: the resistance never reaches ", f, " N"));
        for (int i = 0; i < 300; ++i) {
            const T m = lo + (hi - lo) / T(2);
            if (m == lo || m == hi) break;
            (T(resistance_.value(m)) < f ? lo : hi) = m;
        }
        return lo + (hi - lo) / T(2);
    }

private:
    T mass_;
    R resistance_;
    T thrust_deduction_;
    R per_mass_{resistance_};
};

template <class R, class T>
surge_model(T, R, T) -> surge_model<R, T>;
template <class R, class T>
surge_model(T, R) -> surge_model<R, T>;

} // namespace sectan::ship

// sectan::diagnosis: a loaded "sectan.surge_model/1" file (model/surge_file.hpp) simulated with
// sectan::ship::surge_model and sectan::stepper: a guaranteed bracket of the speed a run's
// inputs produce, plus the file's output offsets (what a speed log would read).
//
//   const auto file = load_surge_model("recalibrated.json");
//   const surge_simulation sim(file);
//   const envelope e = sim.bracket(run, /*u0*/ sim.state_from_measurement(run, 0, run.speed[0]));
//
// The model is m u' + R_i(u) = gain * z(t) + f_i on [t_i, t_i+1) (sample i's inputs held):
// * m, gain, the delay and the engine lag come from the effects' own adjust() (effects.hpp);
// * R_i = d u^l, plus c1 u (linear_damping), plus -k g_i u^n for a channel term k*g*speed^n
//   (g_i its measured part at sample i), plus s k (u + w_i)^2 for wind_drag with s the sign of
//   u + w_i on the bracket (where it is not known, each bound takes the side of x|x| <= x^2 or
//   >= -x^2 that keeps it a bound; see step_with_wind): a power_sum, set on the steppers
//   (set_resistance) whenever it changes;
// * f_i: every force that does not depend on u (constant_resistance, channel terms without
//   speed, wind_drag's -s k w_i^2), evaluated by the effect itself;
// * z: thrust(t - delay), held between samples, through the lag tau z' = T - z, z(t0) = T(t0).
//   Without a lag z is piecewise constant; with one it is constant + exponential on each piece
//   of constant T, given to the stepper exactly as forcing::constant + forcing::exponential in
//   the steppers' time t - t0. Past 600 lag times from the run's start the exponential's
//   amplitude would overflow; there z (monotone on the piece) is cut (so that the cuts of a
//   piece widen the bracket by less than width_tol/10) and the LOWER bound is stepped with the smaller end
//   value, the UPPER bound (a second stepper) with the larger: by the comparison theorem (u'
//   increases with the forcing) they still bracket u.
// The bracket is of this model with the inputs as given (in double, as any forcing); a speed-
// dependent force of an effect not listed above, and wind_drag together with engine_lag (the
// sign argument needs constant forcing on a piece), are refused (invalid_argument naming them).
#pragma once

#include <sectan/diagnosis/data/columns.hpp>
#include <sectan/diagnosis/model/envelope.hpp>
#include <sectan/diagnosis/model/surge_file.hpp>
#include <sectan/error.hpp>
#include <sectan/forcing.hpp>
#include <sectan/resistance.hpp>
#include <sectan/ship/surge_model.hpp>
#include <sectan/stepper.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace sectan::diagnosis {

class surge_simulation {
public:
    using ship_type = sectan::ship::surge_model<sectan::power_sum<double>>;

    explicit surge_simulation(surge_model_file file) : file_(std::move(file)), coeff_(file_.nominal) {
        for (const auto& fe : file_.effects) {
            const effect& e = *fe.effect;
            e.adjust(fe.value.data(), coeff_);
            if (e.has_output()) outputs_.push_back(&fe);
            if (!e.has_force()) continue;
            if (e.id() == "linear_damping") fixed_terms_.push_back({fe.value[0], 1.0});
            else if (e.id() == "wind_drag") wind_ = &fe;
            else if (const auto* c = dynamic_cast<const effects::channel_force*>(&e); c && c->term().has_speed())
                speed_terms_.push_back({&fe, c, speed_power(*c)});
            else if (e.id() == "constant_resistance" || dynamic_cast<const effects::channel_force*>(&e))
                forces_.push_back(&fe);
            else
                throw sectan::invalid_argument(where() + ": effect '" + e.id() +
                                               "' has a speed-dependent force the stepper simulation cannot place in "
                                               "the resistance");
        }
        if (wind_ && coeff_.has_lag && coeff_.lag > 1e-9)
            throw sectan::invalid_argument(where() + ": wind_drag with engine_lag: the stepper simulation decides the "
                                                     "sign of speed + wind on pieces of constant forcing, which a lag has not");
        ship_.emplace(coeff_.mass, base_resistance(), 0.0);
    }

    [[nodiscard]] const surge_model_file& file() const noexcept { return file_; }
    /// mass (with the fitted added mass) and R = d u^l (+ c1 u); thrust deduction 0: the thrust
    /// gain (thrust_factor times thrust_scale) multiplies the thrust instead.
    [[nodiscard]] const ship_type& ship() const noexcept { return *ship_; }
    [[nodiscard]] double thrust_gain() const noexcept { return coeff_.thrust_gain; }
    [[nodiscard]] double delay() const noexcept { return coeff_.has_delay ? coeff_.delay : 0.0; }
    [[nodiscard]] double lag() const noexcept { return coeff_.has_lag ? coeff_.lag : 0.0; }

    /// The sum of the output offsets (sensor_bias, current) at sample i.
    [[nodiscard]] double output_offset(const run_data& run, std::size_t i) const {
        double y = 0;
        for (const auto* fe : outputs_) y += fe->effect->output(fe->value.data(), run, i);
        return y;
    }
    /// The model state u for a measured speed at sample i (the measurement minus the offsets).
    [[nodiscard]] double state_from_measurement(const run_data& run, std::size_t i, double measured) const {
        return measured - output_offset(run, i);
    }

    /// Bracket of the measured speed at the run's sample times from u(t[0]) = u0. Default
    /// width tolerance: the file's noise sigma / 100 (as the diagnosis' envelope).
    [[nodiscard]] envelope bracket(const run_data& run, double u0, sectan::options o = {}) const {
        check_inputs(run);
        if (!o.width_tol && o.edges.empty())
            o.width_tol = std::isfinite(file_.noise_sigma) && file_.noise_sigma > 0 ? file_.noise_sigma / 100 : 1e-4;
        const std::size_t n = run.size();
        envelope env;
        env.lower.resize(n);
        env.upper.resize(n);
        const bool lag = coeff_.has_lag && coeff_.lag > 1e-9;
        const double t0 = run.t.front(), delay_v = delay(), per_thrust = ship_->force_per_thrust();
        // Two steppers: the lower bound is read from `lo`, the upper from `hi`. They get the same
        // model except where a bound is stepped with a bounding forcing or resistance.
        bound lo{ship_->make_stepper(u0, o, 0.0), base_terms()}, hi = lo; // steppers' time: t - t0
        double z = run.thrust[0];
        std::size_t jd = 0; // sample whose thrust is active (delayed)
        auto emit = [&](std::size_t i) {
            const double off = output_offset(run, i);
            env.lower[i] = lo.st.lower() + off;
            env.upper[i] = hi.st.upper() + off;
        };
        emit(0);
        for (std::size_t i = 0; i + 1 < n; ++i) {
            double extra = 0; // u-independent forces on [t_i, t_i+1)
            for (const auto* fe : forces_) extra += fe->effect->force(fe->value.data(), 0.0, run, i);
            auto terms = base_terms();
            for (const auto& s : speed_terms_)
                add_term(terms, -s.fe->value[0] * s.channel->channel_product(run, i), s.power);
            try {
                double a = run.t[i];
                const double b = run.t[i + 1];
                while (a < b) {
                    if (coeff_.has_delay)
                        while (jd + 1 < n && run.t[jd + 1] + delay_v <= a + 1e-12) ++jd;
                    const double tc = coeff_.has_delay ? run.thrust[jd] : run.thrust[i];
                    double piece_end = b;
                    if (coeff_.has_delay && jd + 1 < n && run.t[jd + 1] + delay_v < b - 1e-12)
                        piece_end = run.t[jd + 1] + delay_v;
                    const double f0 = per_thrust * (coeff_.thrust_gain * tc + extra);
                    if (wind_) {
                        step_with_wind(run, i, lo, hi, terms, f0, piece_end - a);
                    } else {
                        lo.use(terms, coeff_.mass);
                        hi.use(terms, coeff_.mass);
                        if (!lag) {
                            lo.st.step(piece_end - a, f0);
                            hi.st.step(piece_end - a, f0);
                        } else {
                            step_with_lag(lo, hi, f0, tc, z, a - t0, piece_end - a, o.width_tol.value_or(1e-4));
                        }
                    }
                    if (piece_end >= b - 1e-12) break;
                    a = piece_end;
                    ++jd;
                }
            } catch (const sectan::input_error&) {
                throw;
            } catch (const sectan::invalid_argument&) {
                throw;
            } catch (const std::exception& e) {
                throw sectan::input_error(sectan::message(where(), ": run '", run.label, "', t = ", run.t[i],
                                                          " s: the stepper simulation failed: ", e.what()));
            }
            emit(i + 1);
        }
        return env;
    }

private:
    using stepper_type = sectan::stepper<double, sectan::power_sum<double>>;
    using terms_type = std::vector<sectan::power_term<double>>;

    /// One bound's stepper and the resistance terms it steps with.
    struct bound {
        stepper_type st;
        terms_type terms;
        void use(const terms_type& t, double mass) {
            if (same_terms(t, terms)) return;
            st.set_resistance(sectan::ship::scale_resistance(sectan::power_sum<double>(t), 1.0 / mass));
            terms = t;
        }
    };

    /// A piece of constant T under the lag: z = tc + (z_a - tc) e^{-(t - a)/lag}.
    void step_with_lag(bound& lo, bound& hi, double f0, double tc, double& z, double a_local, double h,
                       double width_tol) const {
        const double k = ship_->force_per_thrust() * coeff_.thrust_gain;
        if (a_local / coeff_.lag < 600) {
            // exact: constant + exponential in the steppers' time (amplitude finite here)
            const auto f = sectan::forcing::constant<double>{f0} +
                           sectan::forcing::exponential<double>{k * (z - tc) * std::exp(a_local / coeff_.lag),
                                                                -1.0 / coeff_.lag};
            lo.st.step(h, f);
            hi.st.step(h, f);
            z = tc + (z - tc) * std::exp(-h / coeff_.lag);
            return;
        }
        // later in a long run: z is monotone on the piece; each cut steps the lower bound with
        // the smaller of the forcing's end values, the upper bound with the larger. A cut widens
        // the bracket by at most |dF| hc = k |z - tc| hc^2 / lag: cuts keep the piece's sum
        // under a tenth of the width tolerance (at most 4096)
        const double spread = k * std::abs(z - tc) * h * h / coeff_.lag;
        const int cuts = int(std::clamp(std::ceil(spread / (0.1 * width_tol)), 1.0, 4096.0));
        const double hc = h / cuts, decay = std::exp(-hc / coeff_.lag);
        for (int c = 0; c < cuts; ++c) {
            const double z_end = tc + (z - tc) * decay, step = c + 1 == cuts ? h - c * hc : hc;
            const double fa = f0 + k * (z - tc), fb = f0 + k * (z_end - tc);
            lo.st.step(step, std::min(fa, fb));
            hi.st.step(step, std::max(fa, fb));
            z = z_end;
        }
    }

    /// A piece of constant forcing with wind_drag: -k x|x|, x = u + w. With one sign s of x on the
    /// bracket it is -s k (u^2 + 2 w u + w^2), exact. Where the sign is not known the lower bound
    /// takes the smaller of -k x^2 and k x^2 (for k >= 0: x|x| <= x^2, more resistance) and the
    /// upper the larger: both hold for every x, so by the comparison theorem the pair still
    /// brackets u. The equation is autonomous on the
    /// piece, so u is monotone there and the bracket at both ends decides the sign; a piece whose
    /// end contradicts the sign assumed is stepped again (checkpoint) with the bounding forms.
    void step_with_wind(const run_data& run, std::size_t i, bound& lo, bound& hi, const terms_type& terms, double f0,
                        double h) const {
        const double k = wind_->value[0], w = run.wind[i], per_mass = ship_->force_per_thrust();
        auto step_as = [&](bound& b, double s) {
            auto t = terms;
            add_term(t, s * k, 2.0);
            add_term(t, s * 2 * k * w, 1.0);
            b.use(t, coeff_.mass);
            b.st.step(h, f0 - per_mass * s * k * w * w);
        };
        const double x_lo = lo.st.lower() + w, x_hi = hi.st.upper() + w;
        const double s = x_lo >= 0 ? 1.0 : x_hi <= 0 ? -1.0 : 0.0;
        if (s != 0) {
            const auto c_lo = lo.st.checkpoint(), c_hi = hi.st.checkpoint();
            const auto t_lo = lo.terms, t_hi = hi.terms;
            step_as(lo, s);
            step_as(hi, s);
            if (s > 0 ? lo.st.lower() + w >= 0 : hi.st.upper() + w <= 0) return;
            lo.st.restore(c_lo);
            hi.st.restore(c_hi);
            lo.terms = t_lo;
            hi.terms = t_hi;
        }
        const double s_lo = k >= 0 ? 1.0 : -1.0; // the form with the smaller right-hand side
        step_as(lo, s_lo);
        step_as(hi, -s_lo);
    }

    struct speed_term {
        const fitted_effect* fe;
        const effects::channel_force* channel;
        double power;
    };

    static double speed_power(const effects::channel_force& c) {
        double p = 0;
        for (const auto& f : c.term().factors)
            if (f.is_speed()) p += f.abs ? 1 : f.power; // |u| = u for u >= 0 (the model's domain)
        return p;
    }
    static void add_term(std::vector<sectan::power_term<double>>& terms, double c, double p) {
        for (auto& t : terms)
            if (t.p == p) {
                t.c += c;
                return;
            }
        terms.push_back({c, p});
    }
    static bool same_terms(const terms_type& a, const terms_type& b) {
        return a.size() == b.size() &&
               std::equal(a.begin(), a.end(), b.begin(), [](const auto& x, const auto& y) { return x.c == y.c && x.p == y.p; });
    }
    [[nodiscard]] std::vector<sectan::power_term<double>> base_terms() const {
        std::vector<sectan::power_term<double>> t{{coeff_.d, coeff_.l}};
        for (const auto& f : fixed_terms_) add_term(t, f.c, f.p);
        return t;
    }
    [[nodiscard]] sectan::power_sum<double> base_resistance() const { return sectan::power_sum<double>(base_terms()); }

    [[nodiscard]] std::string where() const { return file_.path.empty() ? "surge model" : file_.path; }

    void check_inputs(const run_data& run) const {
        for (const auto& c : file_.inputs)
            if (!find_column(run, c)) {
                throw sectan::input_error(where() + ": run '" + run.label + "' has no column '" + c +
                                          "', which the model reads (inputs: " + sectan::join_names(file_.inputs) + ")");
            }
        if (run.size() < 1) throw sectan::input_error("run '" + run.label + "' has no samples");
    }

    surge_model_file file_;
    coefficients<double> coeff_;
    std::vector<const fitted_effect*> outputs_, forces_;
    std::vector<sectan::power_term<double>> fixed_terms_;
    std::vector<speed_term> speed_terms_;
    const fitted_effect* wind_ = nullptr;
    std::optional<ship_type> ship_;
};

} // namespace sectan::diagnosis

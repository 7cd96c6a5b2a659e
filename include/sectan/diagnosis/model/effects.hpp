// sectan::diagnosis: the effect catalogue as a registry of objects.
//
// An effect is one named change to the nominal model with named parameters. It may change the
// model coefficients (mass, d, l, thrust gain, thrust delay, engine lag), add a force on the
// thrust side that may depend on the simulated speed and the sample's channels, and add an
// offset to the measured speed. The simulator (simulate.hpp) runs on double and on `jet` (jet.hpp),
// so each hook exists for both; `basic_effect<Derived>` writes both from one template.
// New effects (issue 7's `force:...` channel terms) are added by registering objects or a
// resolver for an id grammar; nothing here needs to change.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/model/jet.hpp>
#include <sectan/diagnosis/model/model.hpp>
#include <sectan/error.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace sectan::diagnosis {

/// Model coefficients an effect may adjust; they start at the nominal values.
template <class T>
struct coefficients {
    T mass, d, l, thrust_gain;
    T delay = T(0);       ///< thrust(t - delay)
    T lag = T(0);         ///< engine lag time constant
    bool has_delay = false;
    bool has_lag = false;
    bool l_varies = false; ///< l depends on a fitted parameter (else fixed: cheaper powers)
    explicit coefficients(const nominal_model& m)
        : mass(m.mass), d(m.d), l(m.l), thrust_gain(m.thrust_factor) {}
};

inline constexpr double no_bound = std::numeric_limits<double>::quiet_NaN();

/// One catalogue entry. Parameters are passed as a pointer to this effect's slice.
class effect {
public:
    virtual ~effect() = default;
    [[nodiscard]] virtual std::string id() const = 0;
    [[nodiscard]] virtual std::string description() const = 0;
    [[nodiscard]] virtual std::vector<std::string> param_names() const = 0;
    /// Why the effect cannot be fitted on this data (missing channel...), or nothing.
    [[nodiscard]] virtual std::optional<std::string> skip_reason(const trial_data&) const { return {}; }
    /// Starting point of the fit (the nominal model unless a zero gradient forbids it).
    [[nodiscard]] virtual std::vector<double> initial_guess(const nominal_model&, const trial_data&) const {
        return std::vector<double>(param_names().size(), 0.0);
    }
    /// Further starting points tried when the fit may have local minima (delays, lags).
    [[nodiscard]] virtual std::vector<std::vector<double>> restarts(const nominal_model&, const trial_data&) const {
        return {};
    }
    /// Physical bounds; NaN means none.
    [[nodiscard]] virtual std::vector<double> lower_bounds() const {
        return std::vector<double>(param_names().size(), no_bound);
    }
    [[nodiscard]] virtual std::vector<double> upper_bounds() const {
        return std::vector<double>(param_names().size(), no_bound);
    }
    [[nodiscard]] std::size_t size() const { return param_names().size(); }

    // Model hooks, for double and for jet.
    virtual void adjust(const double*, coefficients<double>&) const {}
    virtual void adjust(const jet*, coefficients<jet>&) const {}
    [[nodiscard]] virtual bool has_force() const { return false; }
    /// Extra force on the thrust side (N; negative = resistance) at speed u on [t_i, t_i+1).
    [[nodiscard]] virtual double force(const double*, double, const run_data&, std::size_t) const { return 0; }
    [[nodiscard]] virtual jet force(const jet*, const jet&, const run_data&, std::size_t) const { return jet(0); }
    [[nodiscard]] virtual bool has_output() const { return false; }
    /// Additive offset to the measured speed at sample i.
    [[nodiscard]] virtual double output(const double*, const run_data&, std::size_t) const { return 0; }
    [[nodiscard]] virtual jet output(const jet*, const run_data&, std::size_t) const { return jet(0); }
};

using effect_ptr = std::shared_ptr<const effect>;

/// Writes both scalar versions of each hook from Derived's templates `adjust_t`, `force_t`,
/// `output_t` (each optional).
template <class Derived>
class basic_effect : public effect {
    const Derived& self() const { return static_cast<const Derived&>(*this); }

public:
    void adjust(const double* p, coefficients<double>& c) const override { adjust_any(p, c); }
    void adjust(const jet* p, coefficients<jet>& c) const override { adjust_any(p, c); }
    bool has_force() const override {
        return requires(const Derived& d, const double* p, const run_data& r) { d.force_t(p, 0.0, r, 0); };
    }
    double force(const double* p, double u, const run_data& r, std::size_t i) const override {
        return force_any(p, u, r, i);
    }
    jet force(const jet* p, const jet& u, const run_data& r, std::size_t i) const override {
        return force_any(p, u, r, i);
    }
    bool has_output() const override {
        return requires(const Derived& d, const double* p, const run_data& r) { d.output_t(p, r, 0); };
    }
    double output(const double* p, const run_data& r, std::size_t i) const override { return output_any(p, r, i); }
    jet output(const jet* p, const run_data& r, std::size_t i) const override { return output_any(p, r, i); }

private:
    template <class T>
    void adjust_any(const T* p, coefficients<T>& c) const {
        if constexpr (requires { self().adjust_t(p, c); }) self().adjust_t(p, c);
    }
    template <class T>
    T force_any(const T* p, const T& u, const run_data& r, std::size_t i) const {
        if constexpr (requires { self().force_t(p, u, r, i); }) return self().force_t(p, u, r, i);
        else return T(0);
    }
    template <class T>
    T output_any(const T* p, const run_data& r, std::size_t i) const {
        if constexpr (requires { self().output_t(p, r, i); }) return self().output_t(p, r, i);
        else return T(0);
    }
};

namespace effects {

/// A typical time step and duration of the data (for starting points and bounds of time effects).
inline double shortest_run_duration(const trial_data& data) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& r : data.runs) d = std::min(d, r.t.back() - r.t.front());
    return std::isfinite(d) ? d : 1.0;
}

struct current : basic_effect<current> {
    std::string id() const override { return "current"; }
    std::string description() const override { return "measured speed = u + c*cos(heading)"; }
    std::vector<std::string> param_names() const override { return {"c"}; }
    std::optional<std::string> skip_reason(const trial_data& data) const override {
        if (!data.has_heading) return "no 'heading' column";
        double lo = 2, hi = -2;
        for (const auto& r : data.runs)
            for (double h : r.heading) {
                const double c = std::cos(h * std::numbers::pi / 180);
                lo = std::min(lo, c);
                hi = std::max(hi, c);
            }
        if (hi - lo < 0.2) return "heading barely varies: a current is indistinguishable from sensor_bias";
        return {};
    }
    template <class T>
    T output_t(const T* p, const run_data& r, std::size_t i) const {
        return p[0] * std::cos(r.heading[i] * std::numbers::pi / 180);
    }
};

struct sensor_bias : basic_effect<sensor_bias> {
    std::string id() const override { return "sensor_bias"; }
    std::string description() const override { return "measured speed = u + b"; }
    std::vector<std::string> param_names() const override { return {"b"}; }
    template <class T>
    T output_t(const T* p, const run_data&, std::size_t) const { return p[0]; }
};

struct added_mass : basic_effect<added_mass> {
    std::string id() const override { return "added_mass"; }
    std::string description() const override { return "mass*(1+k)*u'"; }
    std::vector<std::string> param_names() const override { return {"k"}; }
    std::vector<double> lower_bounds() const override { return {-0.9}; }
    std::vector<double> upper_bounds() const override { return {20.0}; }
    template <class T>
    void adjust_t(const T* p, coefficients<T>& c) const { c.mass = c.mass * (1.0 + p[0]); }
};

struct resistance_scale : basic_effect<resistance_scale> {
    std::string id() const override { return "resistance_scale"; }
    std::string description() const override { return "d*(1+s)*u^l"; }
    std::vector<std::string> param_names() const override { return {"s"}; }
    std::vector<double> lower_bounds() const override { return {-0.9}; }
    std::vector<double> upper_bounds() const override { return {20.0}; }
    template <class T>
    void adjust_t(const T* p, coefficients<T>& c) const { c.d = c.d * (1.0 + p[0]); }
};

struct exponent_shift : basic_effect<exponent_shift> {
    std::string id() const override { return "exponent_shift"; }
    std::string description() const override { return "d*u^(l+dl)"; }
    std::vector<std::string> param_names() const override { return {"dl"}; }
    std::vector<double> lower_bounds() const override { return {-1.0}; }
    std::vector<double> upper_bounds() const override { return {1.0}; }
    template <class T>
    void adjust_t(const T* p, coefficients<T>& c) const {
        c.l = c.l + p[0];
        c.l_varies = true;
    }
};

struct linear_damping : basic_effect<linear_damping> {
    std::string id() const override { return "linear_damping"; }
    std::string description() const override { return "resistance + c1*u"; }
    std::vector<std::string> param_names() const override { return {"c1"}; }
    template <class T>
    T force_t(const T* p, const T& u, const run_data&, std::size_t) const { return -p[0] * u; }
};

struct constant_resistance : basic_effect<constant_resistance> {
    std::string id() const override { return "constant_resistance"; }
    std::string description() const override { return "resistance + r0"; }
    std::vector<std::string> param_names() const override { return {"r0"}; }
    template <class T>
    T force_t(const T* p, const T&, const run_data&, std::size_t) const { return -p[0]; }
};

struct wind_drag : basic_effect<wind_drag> {
    std::string id() const override { return "wind_drag"; }
    std::string description() const override { return "resistance + k*(u+w)*|u+w|, w the 'wind' column"; }
    std::vector<std::string> param_names() const override { return {"k"}; }
    std::optional<std::string> skip_reason(const trial_data& data) const override {
        if (!data.has_wind) return "no 'wind' column";
        return {};
    }
    template <class T>
    T force_t(const T* p, const T& u, const run_data& r, std::size_t i) const {
        const T a = u + r.wind[i];
        return -p[0] * a * (a < 0.0 ? -a : a);
    }
};

struct engine_lag : basic_effect<engine_lag> {
    std::string id() const override { return "engine_lag"; }
    std::string description() const override { return "tau*T_eff' = T - T_eff, T_eff(start) = T(start)"; }
    std::vector<std::string> param_names() const override { return {"tau"}; }
    // tau = 0 is a flat point of the model (exp(-h/tau)), so start inside.
    std::vector<double> initial_guess(const nominal_model&, const trial_data&) const override { return {5.0}; }
    std::vector<std::vector<double>> restarts(const nominal_model&, const trial_data& d) const override {
        return {{std::min(40.0, 0.05 * shortest_run_duration(d))}};
    }
    std::vector<double> lower_bounds() const override { return {0.0}; }
    template <class T>
    void adjust_t(const T* p, coefficients<T>& c) const {
        c.lag = p[0];
        c.has_lag = true;
    }
};

struct thrust_scale : basic_effect<thrust_scale> {
    std::string id() const override { return "thrust_scale"; }
    std::string description() const override { return "eta*thrust_factor*thrust"; }
    std::vector<std::string> param_names() const override { return {"eta"}; }
    std::vector<double> initial_guess(const nominal_model&, const trial_data&) const override { return {1.0}; }
    std::vector<double> lower_bounds() const override { return {0.05}; }
    std::vector<double> upper_bounds() const override { return {20.0}; }
    template <class T>
    void adjust_t(const T* p, coefficients<T>& c) const { c.thrust_gain = c.thrust_gain * p[0]; }
};

struct time_delay : basic_effect<time_delay> {
    std::string id() const override { return "time_delay"; }
    std::string description() const override { return "thrust(t - tau), first value held before the run"; }
    std::vector<std::string> param_names() const override { return {"tau"}; }
    std::vector<double> initial_guess(const nominal_model&, const trial_data&) const override { return {2.0}; }
    std::vector<std::vector<double>> restarts(const nominal_model&, const trial_data& d) const override {
        return {{std::min(30.0, 0.05 * shortest_run_duration(d))}};
    }
    std::vector<double> lower_bounds() const override { return {0.0}; }
    template <class T>
    void adjust_t(const T* p, coefficients<T>& c) const {
        c.delay = p[0];
        c.has_delay = true;
    }
};

} // namespace effects

/// The set of effects a diagnosis may use: fixed entries plus resolvers for id grammars.
class effect_registry {
public:
    using resolver = std::function<effect_ptr(const std::string& id)>;
    /// Proposes data-dependent effects (e.g. one per channel term) for the default candidate set.
    using generator = std::function<std::vector<effect_ptr>(const trial_data&)>;

    void add(effect_ptr e) {
        for (const auto& x : fixed_)
            if (x->id() == e->id()) throw sectan::invalid_argument("effect id '" + e->id() + "' registered twice");
        fixed_.push_back(std::move(e));
    }
    void add_resolver(resolver r) { resolvers_.push_back(std::move(r)); }
    void add_generator(generator g) { generators_.push_back(std::move(g)); }
    /// Applied to every effect resolve() and defaults() hand out (e.g. a prior's bounds, model/priors.hpp).
    using transform = std::function<effect_ptr(effect_ptr)>;
    void add_transform(transform t) { transforms_.push_back(std::move(t)); }

    [[nodiscard]] const std::vector<effect_ptr>& fixed() const { return fixed_; }

    /// The effect with this id; throws input_error when no entry or resolver knows it.
    [[nodiscard]] effect_ptr resolve(const std::string& id) const {
        for (const auto& e : fixed_)
            if (e->id() == id) return transformed(e);
        for (const auto& r : resolvers_)
            if (auto e = r(id)) return transformed(std::move(e));
        std::vector<std::string> known;
        for (const auto& e : fixed_) known.push_back(e->id());
        throw sectan::input_error("unknown effect id '" + id + "' (known: " + sectan::join_names(known) + ")");
    }

    /// The default candidates for this data: fixed entries then generated ones.
    [[nodiscard]] std::vector<effect_ptr> defaults(const trial_data& data) const {
        std::vector<effect_ptr> out = fixed_;
        for (const auto& g : generators_)
            for (auto& e : g(data)) out.push_back(std::move(e));
        for (auto& e : out) e = transformed(std::move(e));
        return out;
    }

private:
    [[nodiscard]] effect_ptr transformed(effect_ptr e) const {
        for (const auto& t : transforms_) e = t(std::move(e));
        return e;
    }
    std::vector<effect_ptr> fixed_;
    std::vector<resolver> resolvers_;
    std::vector<generator> generators_;
    std::vector<transform> transforms_;
};

/// The issue-6 catalogue, in the order of the table.
[[nodiscard]] inline effect_registry catalogue() {
    effect_registry r;
    r.add(std::make_shared<effects::current>());
    r.add(std::make_shared<effects::sensor_bias>());
    r.add(std::make_shared<effects::added_mass>());
    r.add(std::make_shared<effects::resistance_scale>());
    r.add(std::make_shared<effects::exponent_shift>());
    r.add(std::make_shared<effects::linear_damping>());
    r.add(std::make_shared<effects::constant_resistance>());
    r.add(std::make_shared<effects::wind_drag>());
    r.add(std::make_shared<effects::engine_lag>());
    r.add(std::make_shared<effects::thrust_scale>());
    r.add(std::make_shared<effects::time_delay>());
    return r;
}

} // namespace sectan::diagnosis

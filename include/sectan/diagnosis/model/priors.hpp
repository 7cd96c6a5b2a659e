// sectan::diagnosis: parameter priors (`--priors FILE`): bounds, a sign or a fixed value per
// parameter key, applied to every candidate that has the parameter.
//
//   {"maneuvering.X_vr": {"lower": 0, "upper": 20000},
//    "linear_damping.c1": {"sign": "positive"},
//    "force:delta^2.k": {"fixed": -18.2}}
//
// A prior narrows the effect's own bounds (effect::lower_bounds/upper_bounds): apply_priors()
// adds a registry transform that wraps each effect having a prior key in one that reports the
// narrowed bounds, so fit_candidate's bounds and start clamp see them. A fixed value is a bound
// with lower == upper: fit_candidate holds that coordinate constant (a subset manifold), and it
// is neither flagged nor counted as a fitted parameter. A fit that ends on a prior bound gets the
// usual "at_bound" plausibility flag (fit/evaluate.hpp).
#pragma once

#include <sectan/diagnosis/model/channels.hpp>
#include <sectan/diagnosis/model/effects.hpp>
#include <sectan/diagnosis/model/model.hpp>
#include <sectan/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sectan::diagnosis {

/// One parameter's prior; lower/upper include the sign (positive: lower >= 0), NaN: none.
struct parameter_prior {
    std::string key;
    double lower = no_bound, upper = no_bound;
    std::optional<double> fixed;
    std::string sign; ///< "", "positive" or "negative", as given
};

struct parameter_priors {
    std::string source; ///< the file, for messages and the report
    std::vector<parameter_prior> entries;
    [[nodiscard]] const parameter_prior* find(const std::string& key) const {
        for (const auto& e : entries)
            if (e.key == key) return &e;
        return nullptr;
    }
};

namespace detail {
/// A bound for messages: NaN (none) as -inf / inf.
[[nodiscard]] inline double shown_bound(double b, bool lower) { return std::isnan(b) ? (lower ? -INFINITY : INFINITY) : b; }
} // namespace detail

/// Validates a parsed priors document; messages name `source` and the key.
[[nodiscard]] inline parameter_priors parse_priors(const nlohmann::json& j, const std::string& source) {
    if (!j.is_object())
        throw sectan::input_error(source + ": priors must be a JSON object of parameter keys, got " + j.dump());
    parameter_priors out{source, {}};
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string at = source + ": key '" + it.key() + "'";
        const auto& v = it.value();
        if (!v.is_object())
            throw sectan::input_error(at + ": expected an object {lower, upper, sign, fixed}, got " + v.dump());
        parameter_prior p;
        p.key = it.key();
        auto number = [&](const char* f) {
            const auto& x = v.at(f);
            if (!x.is_number() || !std::isfinite(x.get<double>()))
                throw sectan::input_error(at + ": '" + f + "' must be a finite number, got " + x.dump());
            return x.get<double>();
        };
        for (auto f = v.begin(); f != v.end(); ++f) {
            if (f.key() == "lower") p.lower = number("lower");
            else if (f.key() == "upper") p.upper = number("upper");
            else if (f.key() == "fixed") p.fixed = number("fixed");
            else if (f.key() == "sign") {
                if (!f.value().is_string() || (f.value() != "positive" && f.value() != "negative"))
                    throw sectan::input_error(at + ": 'sign' must be \"positive\" or \"negative\", got " +
                                              f.value().dump());
                p.sign = f.value().get<std::string>();
            } else
                throw sectan::input_error(at + ": unknown field '" + f.key() + "' (fields: lower, upper, sign, fixed)");
        }
        if (v.empty()) throw sectan::input_error(at + ": empty prior (give lower, upper, sign or fixed)");
        if (p.sign == "positive") p.lower = std::isnan(p.lower) ? 0.0 : std::max(p.lower, 0.0);
        if (p.sign == "negative") p.upper = std::isnan(p.upper) ? 0.0 : std::min(p.upper, 0.0);
        if (p.lower > p.upper)
            throw sectan::input_error(sectan::message(at, ": lower = ", p.lower, " > upper = ", p.upper,
                                                      p.sign.empty() ? "" : " (with sign " + p.sign + ")"));
        if (p.fixed && (*p.fixed < p.lower || *p.fixed > p.upper))
            throw sectan::input_error(sectan::message(at, ": fixed = ", *p.fixed, " is outside [",
                                                      detail::shown_bound(p.lower, true), ", ",
                                                      detail::shown_bound(p.upper, false), "]"));
        if (p.fixed) p.lower = p.upper = *p.fixed;
        out.entries.push_back(std::move(p));
    }
    return out;
}

/// Reads a priors file (missing file, invalid JSON with line and column, a key twice: errors).
[[nodiscard]] inline parameter_priors read_priors(const std::string& path) {
    return parse_priors(detail::read_json_file(path), path);
}

namespace effects {

/// An effect with narrowed bounds; every other hook is the inner effect's.
class prior_bounded final : public effect {
public:
    prior_bounded(effect_ptr inner, std::vector<double> lo, std::vector<double> hi)
        : inner_(std::move(inner)), lo_(std::move(lo)), hi_(std::move(hi)) {}
    [[nodiscard]] const effect& inner() const { return *inner_; }
    std::string id() const override { return inner_->id(); }
    std::string description() const override { return inner_->description(); }
    std::vector<std::string> param_names() const override { return inner_->param_names(); }
    std::optional<std::string> skip_reason(const trial_data& d) const override { return inner_->skip_reason(d); }
    std::vector<double> initial_guess(const nominal_model& m, const trial_data& d) const override {
        return inner_->initial_guess(m, d);
    }
    std::vector<std::vector<double>> restarts(const nominal_model& m, const trial_data& d) const override {
        return inner_->restarts(m, d);
    }
    std::vector<double> lower_bounds() const override { return lo_; }
    std::vector<double> upper_bounds() const override { return hi_; }
    void adjust(const double* p, coefficients<double>& c) const override { inner_->adjust(p, c); }
    void adjust(const jet* p, coefficients<jet>& c) const override { inner_->adjust(p, c); }
    bool has_force() const override { return inner_->has_force(); }
    double force(const double* p, double u, const run_data& r, std::size_t i) const override {
        return inner_->force(p, u, r, i);
    }
    jet force(const jet* p, const jet& u, const run_data& r, std::size_t i) const override {
        return inner_->force(p, u, r, i);
    }
    bool has_output() const override { return inner_->has_output(); }
    double output(const double* p, const run_data& r, std::size_t i) const override { return inner_->output(p, r, i); }
    jet output(const jet* p, const run_data& r, std::size_t i) const override { return inner_->output(p, r, i); }

private:
    effect_ptr inner_;
    std::vector<double> lo_, hi_;
};

/// A channel term with narrowed bounds, still a channel_force (the model file and the stepper
/// simulation recognise channel terms by type).
class prior_bounded_channel_force final : public channel_force {
public:
    prior_bounded_channel_force(const channel_force& c, std::vector<double> lo, std::vector<double> hi)
        : channel_force(c.term()), lo_(std::move(lo)), hi_(std::move(hi)) {}
    std::vector<double> lower_bounds() const override { return lo_; }
    std::vector<double> upper_bounds() const override { return hi_; }

private:
    std::vector<double> lo_, hi_;
};

} // namespace effects

/// The effect a prior wrapper wraps (else `e` itself).
[[nodiscard]] inline const effect& underlying(const effect& e) {
    if (const auto* w = dynamic_cast<const effects::prior_bounded*>(&e)) return w->inner();
    return e;
}


/// `e` with the priors on its keys (`e` itself when it has none). The effect's own bounds are
/// intersected with the prior's; an empty intersection, or a fixed value outside them, is an error.
[[nodiscard]] inline effect_ptr with_priors(effect_ptr e, const parameter_priors& priors) {
    const auto names = e->param_names();
    auto lo = e->lower_bounds(), hi = e->upper_bounds();
    bool any = false;
    for (std::size_t q = 0; q < names.size(); ++q) {
        const auto* p = priors.find(e->id() + "." + names[q]);
        if (!p) continue;
        any = true;
        const std::string at = priors.source + ": key '" + p->key + "'";
        if (p->fixed && ((!std::isnan(lo[q]) && *p->fixed < lo[q]) || (!std::isnan(hi[q]) && *p->fixed > hi[q])))
            throw sectan::input_error(sectan::message(at, ": fixed = ", *p->fixed, " is outside the effect's bounds [",
                                                      detail::shown_bound(lo[q], true), ", ",
                                                      detail::shown_bound(hi[q], false), "]"));
        if (!std::isnan(p->lower)) lo[q] = std::isnan(lo[q]) ? p->lower : std::max(lo[q], p->lower);
        if (!std::isnan(p->upper)) hi[q] = std::isnan(hi[q]) ? p->upper : std::min(hi[q], p->upper);
        if (lo[q] > hi[q])
            throw sectan::input_error(sectan::message(
                at, ": the prior [", detail::shown_bound(p->lower, true), ", ", detail::shown_bound(p->upper, false),
                "] does not meet the effect's bounds (together [", lo[q], ", ", hi[q], "])"));
    }
    if (!any) return e;
    if (const auto* c = dynamic_cast<const effects::channel_force*>(e.get()))
        return std::make_shared<effects::prior_bounded_channel_force>(*c, std::move(lo), std::move(hi));
    return std::make_shared<effects::prior_bounded>(std::move(e), std::move(lo), std::move(hi));
}

/// Makes every effect `registry` hands out carry `priors`.
inline void apply_priors(effect_registry& registry, const parameter_priors& priors) {
    registry.add_transform([priors](effect_ptr e) { return with_priors(std::move(e), priors); });
}

/// Every prior key is a parameter of one of `pool` (the candidate effects, skipped ones
/// included); else input_error naming the file, the key and the known keys.
inline void check_prior_keys(const parameter_priors& priors, const std::vector<effect_ptr>& pool) {
    std::vector<std::string> known;
    for (const auto& e : pool)
        for (const auto& n : e->param_names()) known.push_back(e->id() + "." + n);
    for (const auto& p : priors.entries)
        if (std::find(known.begin(), known.end(), p.key) == known.end()) {
            std::string list;
            for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
            throw sectan::input_error(priors.source + ": key '" + p.key +
                                      "' is not a parameter of any candidate effect (known keys: " + list + ")");
        }
}

/// `registry` with `priors` applied, after checking every prior key against the candidates of
/// `data` (the ids in `effects`, else the registry's defaults); `registry` itself without priors.
[[nodiscard]] inline effect_registry registry_with_priors(const effect_registry& registry,
                                                          const std::vector<std::string>& effects,
                                                          const std::optional<parameter_priors>& priors,
                                                          const trial_data& data) {
    if (!priors) return registry;
    std::vector<effect_ptr> pool;
    if (effects.empty()) pool = registry.defaults(data);
    else
        for (const auto& id : effects) pool.push_back(registry.resolve(id));
    check_prior_keys(*priors, pool);
    auto out = registry;
    apply_priors(out, *priors);
    return out;
}

} // namespace sectan::diagnosis

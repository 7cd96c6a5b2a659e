// sectan::diagnosis: the `maneuvering` family, the MMG surge polynomial as one effect.
//
//   maneuvering:  F = X_vv v^2 + X_vr v r + X_rr r^2 + X_dd delta^2
//   maneuvering4: the same + X_vvvv v^4
//
// v, r, delta are measured columns (body-frame sway speed m/s, yaw rate rad/s, rudder angle rad;
// default names v, r, delta, set by maneuvering_columns / `--maneuvering-columns`). F enters the
// surge equation on the thrust side like a channel term: each monomial is a channel_force
// (model/channels.hpp), so column lookup and caching are that class's. The parameters are N per
// unit of their monomial; nondimensional() converts them to the MMG form of Yasukawa & Yoshimura
// (2015), docs/diagnosis.md "The maneuvering family and priors".
#pragma once

#include <sectan/diagnosis/model/channels.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sectan::diagnosis {

/// The columns the family reads.
struct maneuvering_columns {
    std::string v = "v", r = "r", delta = "delta";
};

inline constexpr std::string_view maneuvering_id = "maneuvering";
inline constexpr std::string_view maneuvering4_id = "maneuvering4";

namespace effects {

class maneuvering : public basic_effect<maneuvering> {
public:
    maneuvering(maneuvering_columns c, bool quartic) : cols_(std::move(c)), quartic_(quartic) {
        for (const auto& t : terms()) terms_.emplace_back(t);
    }
    /// The monomials, in the order of param_names(): the family is their sum, so it is exported
    /// (`--model-out`) as these channel terms.
    [[nodiscard]] std::vector<channel_term> terms() const {
        std::vector<channel_term> t{{{{cols_.v, 2}}}, {{{cols_.v}, {cols_.r}}}, {{{cols_.r, 2}}}, {{{cols_.delta, 2}}}};
        if (quartic_) t.push_back({{{cols_.v, 4}}});
        return t;
    }
    [[nodiscard]] const maneuvering_columns& columns() const { return cols_; }
    [[nodiscard]] bool quartic() const { return quartic_; }

    std::string id() const override { return std::string(quartic_ ? maneuvering4_id : maneuvering_id); }
    std::string description() const override {
        return "MMG surge force X_vv v^2 + X_vr v r + X_rr r^2 + X_dd delta^2" +
               std::string(quartic_ ? " + X_vvvv v^4" : "") + " (v = " + cols_.v + ", r = " + cols_.r +
               ", delta = " + cols_.delta + ")";
    }
    std::vector<std::string> param_names() const override {
        std::vector<std::string> n{"X_vv", "X_vr", "X_rr", "X_dd", "X_vvvv"};
        n.resize(quartic_ ? 5 : 4);
        return n;
    }
    std::optional<std::string> skip_reason(const trial_data& data) const override {
        for (const auto& t : terms_)
            if (auto why = t.skip_reason(data)) return id() + ": " + *why;
        return {};
    }
    template <class T>
    T force_t(const T* p, const T& u, const run_data& r, std::size_t i) const {
        T f(0.0);
        for (std::size_t q = 0; q < terms_.size(); ++q) f = f + terms_[q].force(p + q, u, r, i);
        return f;
    }

private:
    maneuvering_columns cols_;
    bool quartic_;
    std::vector<channel_force> terms_;
};

} // namespace effects

/// Registers `maneuvering` and `maneuvering4` as resolvable ids (not default candidates: name
/// them in diagnose_options::effects / `--effects`).
inline void add_maneuvering(effect_registry& registry, maneuvering_columns c = {}) {
    registry.add_resolver([c](const std::string& id) -> effect_ptr {
        if (id == maneuvering_id) return std::make_shared<effects::maneuvering>(c, false);
        if (id == maneuvering4_id) return std::make_shared<effects::maneuvering>(c, true);
        return nullptr;
    });
}

/// Parses `--maneuvering-columns v_b,r,delta` (three column names, in the order v, r, delta).
[[nodiscard]] inline maneuvering_columns parse_maneuvering_columns(const std::vector<std::string>& names) {
    if (names.size() != 3)
        throw sectan::input_error(sectan::message("--maneuvering-columns: expected 3 column names (v,r,delta), got ",
                                                  names.size()));
    for (const auto& n : names)
        if (n.empty() || n == "speed")
            throw sectan::input_error("--maneuvering-columns: '" + n + "' is not a measured column name");
    return {names[0], names[1], names[2]};
}

/// The ship's dimensions for the nondimensional form (NaN: not given).
struct ship_dimensions {
    double lpp = NAN, draft = NAN, rho = NAN;
    [[nodiscard]] bool complete() const { return std::isfinite(lpp) && std::isfinite(draft) && std::isfinite(rho); }
};

/// The model file's optional lpp, draft, rho.
[[nodiscard]] inline ship_dimensions dimensions_of(const nominal_model& m) { return {m.lpp, m.draft, m.rho}; }

/// One fitted MMG coefficient in both forms.
struct maneuvering_coefficient {
    std::string name, unit;    ///< "X_vr", "kg"
    double value = NAN, stderr_value = NAN;
    double nondim = NAN, nondim_stderr = NAN; ///< X' (NaN without complete dimensions)
    double scale = NAN;        ///< value = nondim * scale
    bool uses_reference_speed = false;        ///< scale contains U_ref (X_dd, X_vvvv)
};

/// Converts fitted coefficients (param_names() order) to X' = X / (1/2 rho L d U^2) with
/// v' = v/U, r' = r L/U. For v^2, v r, r^2 the sample's U cancels: X_vv = X'_vv q1,
/// X_vr = X'_vr q1 L, X_rr = X'_rr q1 L^2 (q1 = 1/2 rho L d). For delta^2 and v^4 it does not:
/// X_dd = X'_dd q1 U^2 and X_vvvv = X'_vvvv q1 / U^2, taken at u_ref (reference_speed()).
[[nodiscard]] inline std::vector<maneuvering_coefficient>
nondimensional(const std::vector<double>& value, const std::vector<double>& stderr_value, const ship_dimensions& s,
               double u_ref) {
    const double q1 = 0.5 * s.rho * s.lpp * s.draft, L = s.lpp, U2 = u_ref * u_ref;
    struct row {
        const char* name;
        const char* unit;
        double scale;
        bool ref;
    };
    const row rows[] = {{"X_vv", "kg/m", q1, false},
                        {"X_vr", "kg", q1 * L, false},
                        {"X_rr", "kg m", q1 * L * L, false},
                        {"X_dd", "N/rad^2", q1 * U2, true},
                        {"X_vvvv", "kg s^2/m^3", q1 / U2, true}};
    std::vector<maneuvering_coefficient> out;
    for (std::size_t q = 0; q < value.size() && q < 5; ++q) {
        maneuvering_coefficient c{rows[q].name, rows[q].unit, value[q],
                                  q < stderr_value.size() ? stderr_value[q] : NAN};
        c.uses_reference_speed = rows[q].ref;
        if (s.complete() && (!rows[q].ref || u_ref > 0)) {
            c.scale = rows[q].scale;
            c.nondim = c.value / c.scale;
            c.nondim_stderr = c.stderr_value / c.scale;
        }
        out.push_back(std::move(c));
    }
    return out;
}

/// U_ref: the mean over every sample of the resultant speed sqrt(speed^2 + v^2), v the family's
/// sway column (0 when no run has it).
[[nodiscard]] inline double reference_speed(const trial_data& data, const maneuvering_columns& c) {
    double s = 0;
    std::size_t n = 0;
    for (const auto& r : data.runs) {
        const auto* v = find_column(r, c.v);
        if (!v || v->size() != r.size()) continue;
        for (std::size_t i = 0; i < r.size(); ++i, ++n) s += std::sqrt(r.speed[i] * r.speed[i] + (*v)[i] * (*v)[i]);
    }
    return n ? s / double(n) : 0.0;
}

} // namespace sectan::diagnosis

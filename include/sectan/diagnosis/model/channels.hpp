// sectan::diagnosis: candidate force terms built from the data's measured channels.
//
//   mass*u' + R(u) = thrust_factor*thrust + k*g(t, u)
//
// g is a product of factors, named by a small pinned grammar:
//
//   id     := "force:" factor ("*" factor)*
//   factor := name | name "^" N | "|" name "|"        (N an integer, 1..8)
//   name   := a column of the data (a channel, `heading`, `wind` or `thrust`) or `speed`
//
// `speed` is the SIMULATED speed u, so a term with it is state dependent (it feeds back into
// the dynamics); every other name is the measured column at the sample. Examples:
// `force:v*r`, `force:delta^2*speed^2`, `force:wind*|wind|`. The parameter is `k` (N per unit
// of g), keyed `force:v*r.k`.
//
// add_channel_terms() registers a resolver for the grammar and a generator proposing, for the
// chosen channels x, y: x, x^2, x*|x| and every product x*y (plus x^2*speed^2 when asked).
// The diagnosis fits every single term; pairs of effects are formed from the best singles only
// (diagnose_options::pair_anchors), which keeps the search affordable.
#pragma once

#include <sectan/diagnosis/data/columns.hpp>
#include <sectan/diagnosis/model/effects.hpp>
#include <sectan/error.hpp>
#include <sectan/numeric/scalar.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sectan::diagnosis {

/// One factor of a channel term: column^power, or |column| (abs) .
struct channel_factor {
    std::string name;
    int power = 1;
    bool abs = false;
    [[nodiscard]] bool is_speed() const { return name == "speed"; }
    [[nodiscard]] std::string text() const {
        if (abs) return "|" + name + "|";
        return power == 1 ? name : name + "^" + std::to_string(power);
    }
};

/// A parsed `force:...` id.
struct channel_term {
    std::vector<channel_factor> factors;
    [[nodiscard]] std::string id() const {
        std::string s = "force:";
        for (std::size_t i = 0; i < factors.size(); ++i) s += (i ? "*" : "") + factors[i].text();
        return s;
    }
    [[nodiscard]] bool has_speed() const {
        return std::any_of(factors.begin(), factors.end(), [](const auto& f) { return f.is_speed(); });
    }
};

inline constexpr std::string_view channel_term_prefix = "force:";
inline constexpr int channel_term_max_power = 8;
inline constexpr std::size_t channel_term_max_factors = 6;

namespace detail {

inline bool is_name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '-';
}

[[noreturn]] inline void term_fail(std::string_view id, std::size_t pos, const std::string& what) {
    throw sectan::input_error(sectan::message("effect id '", id, "', column ", pos + 1, ": ", what,
                                                      " (grammar: force:<factor>*<factor>..., a factor being "
                                                      "name, name^N or |name|)"));
}

} // namespace detail

/// True when `id` uses the channel-term grammar (starts with "force:").
[[nodiscard]] inline bool is_channel_term_id(std::string_view id) {
    return id.substr(0, channel_term_prefix.size()) == channel_term_prefix;
}

/// Parses a `force:...` id; input_error names the offending character's column in the id.
[[nodiscard]] inline channel_term parse_channel_term(std::string_view id) {
    if (!is_channel_term_id(id)) detail::term_fail(id, 0, "does not start with 'force:'");
    channel_term term;
    std::size_t p = channel_term_prefix.size();
    auto read_name = [&]() {
        const std::size_t b = p;
        while (p < id.size() && detail::is_name_char(id[p])) ++p;
        if (p == b)
            detail::term_fail(id, b, b < id.size() ? "expected a column name, found '" + std::string(1, id[b]) + "'"
                                                   : "expected a column name at the end");
        return std::string(id.substr(b, p - b));
    };
    while (true) {
        channel_factor f;
        if (p < id.size() && id[p] == '|') {
            ++p;
            f.name = read_name();
            if (p >= id.size() || id[p] != '|') detail::term_fail(id, p, "missing closing '|'");
            ++p;
            f.abs = true;
        } else {
            f.name = read_name();
            if (p < id.size() && id[p] == '^') {
                const std::size_t b = ++p;
                while (p < id.size() && id[p] >= '0' && id[p] <= '9') ++p;
                if (p == b) detail::term_fail(id, b, "expected an integer exponent after '^'");
                const int n = p - b > 2 ? 99 : std::stoi(std::string(id.substr(b, p - b)));
                if (n < 1 || n > channel_term_max_power)
                    detail::term_fail(id, b, sectan::message("exponent ", std::string(id.substr(b, p - b)),
                                                                     " outside 1..", channel_term_max_power));
                f.power = n;
            }
        }
        term.factors.push_back(std::move(f));
        if (term.factors.size() > channel_term_max_factors)
            detail::term_fail(id, p, sectan::message("more than ", channel_term_max_factors, " factors"));
        if (p == id.size()) break;
        if (id[p] != '*') detail::term_fail(id, p, "expected '*' or the end, found '" + std::string(1, id[p]) + "'");
        ++p;
    }
    return term;
}

namespace effects {

/// The effect of one channel term: a force k*g on the thrust side.
class channel_force : public effect {
public:
    explicit channel_force(channel_term term) : term_(std::move(term)), id_(term_.id()), serial_(next_serial()) {
        for (const auto& f : term_.factors) {
            if (f.is_speed()) {
                index_.push_back(-1);
                continue;
            }
            auto it = std::find(columns_.begin(), columns_.end(), f.name);
            index_.push_back(int(it - columns_.begin()));
            if (it == columns_.end()) columns_.push_back(f.name);
        }
        has_speed_ = term_.has_speed();
    }
    [[nodiscard]] const channel_term& term() const { return term_; }

    std::string id() const override { return id_; }
    std::string description() const override {
        return "force k*g on the thrust side, g = " + id_.substr(channel_term_prefix.size()) +
               (term_.has_speed() ? " (speed = simulated speed)" : "");
    }
    std::vector<std::string> param_names() const override { return {"k"}; }
    std::optional<std::string> skip_reason(const trial_data& data) const override {
        for (const auto& c : columns_)
            for (const auto& r : data.runs)
                if (!find_column(r, c)) return "no column '" + c + "' in run '" + r.label + "'";
        if (term_.has_speed()) return {};
        // A term constant over the data is constant_resistance again: it cannot be told apart.
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& r : data.runs)
            for (std::size_t i = 0; i < r.size(); ++i) {
                const double g = channel_product(r, i);
                lo = std::min(lo, g);
                hi = std::max(hi, g);
            }
        if (!(hi - lo > 1e-9 * std::max({std::abs(lo), std::abs(hi), 1e-300})))
            return sectan::message("g = ", id_.substr(channel_term_prefix.size()),
                                           " is constant on the data (", lo,
                                           "): indistinguishable from constant_resistance");
        return {};
    }

    bool has_force() const override { return true; }
    double force(const double* p, double u, const run_data& r, std::size_t i) const override {
        return force_t(p, u, r, i);
    }
    jet force(const jet* p, const jet& u, const run_data& r, std::size_t i) const override {
        return force_t(p, u, r, i);
    }

    /// The measured part of g (all factors but `speed`) at sample i.
    [[nodiscard]] double channel_product(const run_data& r, std::size_t i) const {
        const auto& cols = columns_of(r, i);
        double g = 1;
        for (std::size_t q = 0; q < index_.size(); ++q) {
            if (index_[q] < 0) continue;
            const auto& f = term_.factors[q];
            const double x = (*cols[std::size_t(index_[q])])[i];
            g *= f.abs ? std::abs(x) : int_pow(x, f.power);
        }
        return g;
    }
    /// The speed part of g at simulated speed u.
    template <class T>
    [[nodiscard]] T speed_product(const T& u) const {
        T g(1.0);
        for (const auto& f : term_.factors) {
            if (!f.is_speed()) continue;
            if (f.abs) g = g * (sectan::numeric::scalar_part(u) < 0 ? -u : u);
            else
                for (int q = 0; q < f.power; ++q) g = g * u;
        }
        return g;
    }

private:
    template <class T>
    T force_t(const T* p, const T& u, const run_data& r, std::size_t i) const {
        const double g = channel_product(r, i);
        if (!has_speed_) return p[0] * g;
        return p[0] * g * speed_product(u);
    }

    static double int_pow(double x, int n) {
        double y = 1;
        for (int q = 0; q < n; ++q) y *= x;
        return y;
    }

    // Column lookups are cached per thread and effect (by a serial number, never reused, unlike
    // an address): the simulator asks for the samples of a run in order, starting at sample 0,
    // so a request for sample 0 (or another run, or an index past the cached length) refreshes
    // the cache; a run destroyed in between is never followed.
    static std::uint64_t next_serial() {
        static std::atomic<std::uint64_t> n{0};
        return ++n;
    }
    struct cache_slot {
        std::uint64_t owner = 0;
        const run_data* run = nullptr;
        std::size_t size = 0;
        std::vector<const std::vector<double>*> cols;
    };
    const std::vector<const std::vector<double>*>& columns_of(const run_data& r, std::size_t i) const {
        thread_local std::array<cache_slot, 8> slots;
        thread_local std::size_t next = 0;
        cache_slot* s = nullptr;
        for (auto& c : slots)
            if (c.owner == serial_) s = &c;
        if (!s) {
            s = &slots[next];
            next = (next + 1) % slots.size();
            s->owner = serial_;
            s->run = nullptr;
        }
        if (i == 0 || s->run != &r || i >= s->size) {
            s->cols.clear();
            for (const auto& c : columns_) {
                const auto* col = find_column(r, c);
                if (!col || col->size() != r.size())
                    throw sectan::input_error("effect '" + id_ + "': no column '" + c + "' in run '" + r.label + "'");
                s->cols.push_back(col);
            }
            s->run = &r;
            s->size = r.size();
        }
        return s->cols;
    }

    channel_term term_;
    std::string id_;
    std::vector<std::string> columns_; ///< distinct measured columns, in factor order
    std::vector<int> index_;           ///< per factor: its column in columns_, -1 for speed
    bool has_speed_ = false;
    std::uint64_t serial_;
};

} // namespace effects

/// Which channel terms the generator proposes.
struct channel_term_options {
    /// Channels to build terms from; empty: every extra numeric column of the data (not `heading`,
    /// `wind`, `thrust`: name them here, or use ids such as force:wind*|wind|, to get their terms).
    std::vector<std::string> channels;
    bool squares = true;        ///< x^2
    bool abs_squares = true;    ///< x*|x|
    bool products = true;       ///< x*y for every pair of channels
    bool speed_scaled = false;  ///< x^2*speed^2 (forces scaling with the dynamic pressure)
};

/// The channels the generator uses on `data` (in file order), validated against the data.
[[nodiscard]] inline std::vector<std::string> term_channels(const trial_data& data, const channel_term_options& o) {
    if (o.channels.empty()) return data.channel_names; // wind has its catalogue effect, wind_drag
    for (const auto& c : o.channels) {
        if (c == "speed")
            throw sectan::input_error("--channels: 'speed' is the simulated speed, not a channel");
        if (data.runs.empty() || !find_column(data.runs.front(), c)) {
            throw sectan::input_error(data.source + ": --channels names '" + c +
                                      "', which is not a column of the data (" +
                                      (data.channel_names.empty() ? "it has no channel columns"
                                                                  : "channels: " + sectan::join_names(data.channel_names)) +
                                      ")");
        }
    }
    return o.channels;
}

/// Before any work: every column the `force:...` id names is in `data` (a typo such as
/// force:nosuch is an error, not a skipped candidate). The message names the id, the column
/// and the columns there are.
inline void check_term_columns(const trial_data& data, std::string_view id) {
    for (const auto& f : parse_channel_term(id).factors) {
        if (f.is_speed()) continue;
        for (const auto& r : data.runs)
            if (!find_column(r, f.name)) {
                auto known = data.channel_names; // what find_column() finds
                if (data.has_heading) known.emplace_back("heading");
                if (data.has_wind) known.emplace_back("wind");
                known.emplace_back("thrust");
                throw sectan::input_error(data.source + ": effect id '" + std::string(id) + "' names column '" +
                                          f.name + "', which run '" + r.label + "' does not have (columns: " +
                                          sectan::join_names(known) + "; and speed, the simulated speed)");
            }
    }
}

/// The candidate terms for `data`: singles x, x^2, x*|x| (x^2*speed^2), then products x*y. A
/// constant channel gets only its single term (reported as skipped: it is constant_resistance
/// again); its squares and products would merely rescale other candidates.
[[nodiscard]] inline std::vector<channel_term> generate_channel_terms(const trial_data& data,
                                                                      const channel_term_options& o = {}) {
    const auto all = term_channels(data, o);
    std::vector<std::string> ch;
    std::vector<channel_term> out;
    for (const auto& x : all) {
        out.push_back({{{x}}});
        if (constant_column(data, x)) continue;
        ch.push_back(x);
        if (o.squares) out.push_back({{{x, 2}}});
        if (o.abs_squares) out.push_back({{{x}, {x, 1, true}}});
        if (o.speed_scaled) out.push_back({{{x, 2}, {"speed", 2}}});
    }
    if (o.products)
        for (std::size_t a = 0; a < ch.size(); ++a)
            for (std::size_t b = a + 1; b < ch.size(); ++b) out.push_back({{{ch[a]}, {ch[b]}}});
    return out;
}

/// Makes the effect for a channel term id (throws input_error on a malformed id).
[[nodiscard]] inline effect_ptr make_channel_force(std::string_view id) {
    return std::make_shared<effects::channel_force>(parse_channel_term(id));
}

/// Registers the grammar (so `--effects force:v*r` resolves) and the generator of default
/// candidates (so a run without `--effects` tries every generated term next to the catalogue).
inline void add_channel_terms(effect_registry& registry, channel_term_options o = {}) {
    registry.add_resolver([](const std::string& id) -> effect_ptr {
        if (!is_channel_term_id(id)) return nullptr;
        return make_channel_force(id);
    });
    registry.add_generator([o](const trial_data& data) {
        std::vector<effect_ptr> out;
        for (const auto& t : generate_channel_terms(data, o)) out.push_back(std::make_shared<effects::channel_force>(t));
        return out;
    });
}

/// The issue-6 catalogue plus the channel terms.
[[nodiscard]] inline effect_registry catalogue_with_channels(channel_term_options o = {}) {
    auto r = catalogue();
    add_channel_terms(r, std::move(o));
    return r;
}

} // namespace sectan::diagnosis

// sectan::diagnosis: derived channels (`--derive NAME=EXPR`) and the choice of the speed column
// (`--speed NAME`), applied to the trial data before anything else (screening, fitting).
//
//   auto cols = {parse_derive("u_b=speed*cos(heading deg)+v*sin(heading deg)"),
//                parse_derive("v_b=-speed*sin(heading deg)+v*cos(heading deg)")};
//   derive_columns(data, cols);      // each run gets u_b, v_b as channels, in order
//   select_speed(data, "u_b");       // the surge model now fits u_b; u_b is no longer a channel
//
// Expressions are evaluated by muparser (Debian libmuparser-dev): + - * / ^ (right-associative,
// binding tighter than unary -), parentheses, numbers, sin/cos/abs/sqrt and muparser's other
// built-ins, and every column of the run by name: `t` (run-local s), `thrust`, `speed`,
// `heading`, `wind` (when present) and the extra numeric columns, including earlier derived
// ones. `deg` is a POSTFIX operator (x deg = x*pi/180): `heading deg`, `(a + b) deg`; a
// function call `deg(x)` is refused with that hint (muparser cannot give one name both roles).
// Every failure is an input_error naming the expression and the 1-based column inside the
// `NAME=EXPR` text, the unknown column (with the columns there are), the clashing name, or the
// run, sample and time of a non-finite result.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/error.hpp>

#include <muParser.h> // muparser (Debian libmuparser-dev)

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <deque>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sectan::diagnosis {

/// One `NAME=EXPR` of --derive, as given (`text`) and split.
struct derived_column {
    std::string text;        ///< the whole argument, quoted in messages
    std::string name;        ///< the new column
    std::string expr;        ///< the expression (text after the first '=')
    std::size_t expr_offset; ///< index of expr's first character in text (for error columns)
};

namespace detail {

inline double deg_to_rad(double x) { return x * std::numbers::pi / 180.0; }

inline bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
inline bool is_ident_char(char c) { return is_ident_start(c) || (c >= '0' && c <= '9'); }

[[noreturn]] inline void derive_fail(const derived_column& d, std::size_t pos_in_expr, const std::string& what,
                                     const std::string& prefix = "") {
    throw sectan::input_error(sectan::message(prefix, "--derive '", d.text, "', column ",
                                              d.expr_offset + pos_in_expr + 1, ": ", what));
}

/// Gives `p` the `deg` postfix operator and the expression (`deg(` refused with a hint).
inline void setup_parser(mu::Parser& p, const derived_column& d) {
    p.DefinePostfixOprt("deg", deg_to_rad);
    // `deg(` is a call of a name muparser only knows as a postfix operator: say so.
    for (std::size_t i = d.expr.find("deg"); i != std::string::npos; i = d.expr.find("deg", i + 1)) {
        if (i > 0 && is_ident_char(d.expr[i - 1])) continue;
        std::size_t j = i + 3;
        if (j < d.expr.size() && is_ident_char(d.expr[j])) continue;
        while (j < d.expr.size() && d.expr[j] == ' ') ++j;
        if (j < d.expr.size() && d.expr[j] == '(')
            derive_fail(d, i, "'deg' is a postfix operator, not a function: write 'x deg' or '(x) deg', not 'deg(x)'");
    }
    p.SetExpr(d.expr);
}

/// The identifier at the start of `token` ("" when it starts otherwise).
inline std::string leading_name(const std::string& token) {
    if (token.empty() || !is_ident_start(token[0])) return {};
    std::size_t n = 1;
    while (n < token.size() && is_ident_char(token[n])) ++n;
    return token.substr(0, n);
}

/// A number as a person writes it (6 significant digits): times and values in messages.
inline std::string short_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

/// muparser's error as one line with the column in the NAME=EXPR text.
[[noreturn]] inline void derive_syntax_fail(const derived_column& d, const mu::Parser::exception_type& e,
                                            const std::string& prefix = "") {
    // muparser puts an unexpected end one past the end: point just after the last character.
    const auto pos = std::min(std::size_t(std::max(e.GetPos(), 0)), d.expr.size());
    std::string what;
    switch (e.GetCode()) {
    case mu::ecUNEXPECTED_EOF: what = "unexpected end of the expression"; break;
    case mu::ecMISSING_PARENS: what = "missing ')'"; break;
    case mu::ecEMPTY_EXPRESSION: what = "empty expression"; break;
    case mu::ecUNASSIGNABLE_TOKEN: {
        const auto name = leading_name(e.GetToken());
        what = "unexpected '" + (name.empty() ? e.GetToken().substr(0, 1) : name) + "'";
        break;
    }
    default: {
        what = e.GetMsg(); // muparser's own words ("Unexpected value "4" found at position 2.")
        if (auto at = what.find(" at position "); at != std::string::npos) what.erase(at);
        while (!what.empty() && what.back() == '.') what.pop_back();
        if (!what.empty()) what[0] = char(std::tolower(static_cast<unsigned char>(what[0])));
    }
    }
    derive_fail(d, pos, what, prefix);
}

/// The names an expression may use on `data`, in the order listed in messages.
inline std::vector<std::string> derive_inputs(const trial_data& data) {
    std::vector<std::string> names{"t", "thrust", "speed"};
    if (data.has_heading) names.emplace_back("heading");
    if (data.has_wind) names.emplace_back("wind");
    for (const auto& c : data.channel_names) names.push_back(c);
    return names;
}

inline std::vector<double>* derive_column_of(run_data& r, const std::string& name) {
    if (name == "t") return &r.t;
    if (name == "thrust") return &r.thrust;
    if (name == "speed") return &r.speed;
    if (name == "heading") return r.heading.empty() ? nullptr : &r.heading;
    if (name == "wind") return r.wind.empty() ? nullptr : &r.wind;
    auto it = r.channels.find(name);
    return it == r.channels.end() ? nullptr : &it->second;
}

} // namespace detail

/// Splits and checks one `NAME=EXPR` (name form, expression syntax); the columns it names are
/// checked against the data by derive_columns.
[[nodiscard]] inline derived_column parse_derive(std::string_view text) {
    derived_column d{std::string(text), {}, {}, 0};
    const auto eq = text.find('=');
    if (eq == std::string_view::npos)
        throw sectan::input_error("--derive '" + d.text + "': expected NAME=EXPR (e.g. u_b=speed*cos(heading deg))");
    std::size_t b = 0, e = eq;
    while (b < e && text[b] == ' ') ++b;
    while (e > b && text[e - 1] == ' ') --e;
    d.name = std::string(text.substr(b, e - b));
    d.expr = std::string(text.substr(eq + 1));
    d.expr_offset = eq + 1;
    if (d.name.empty() || !detail::is_ident_start(d.name[0]) ||
        !std::all_of(d.name.begin(), d.name.end(), detail::is_ident_char))
        throw sectan::input_error(sectan::message("--derive '", d.text, "', column ", b + 1, ": the name '", d.name,
                                                  "' must be a letter or '_' followed by letters, digits, '_'"));
    if (d.name == "deg" || d.name == "run")
        throw sectan::input_error("--derive '" + d.text + "', column " + std::to_string(b + 1) + ": '" + d.name +
                                  "' is reserved (" + (d.name == "deg" ? "the degree operator" : "the run label") + ")");
    // Syntax alone: every unknown name is taken for a column here (defined as it is met; a
    // variable factory would shadow the postfix `deg`).
    mu::Parser p;
    std::deque<double> slots;
    for (;;) {
        try {
            detail::setup_parser(p, d);
            (void)p.Eval();
            break;
        } catch (const mu::Parser::exception_type& ex) {
            const auto name = detail::leading_name(ex.GetToken());
            if (ex.GetCode() != mu::ecUNASSIGNABLE_TOKEN || name.empty() || p.GetVar().count(name))
                detail::derive_syntax_fail(d, ex);
            try {
                p.DefineVar(name, &slots.emplace_back(0.0));
            } catch (const mu::Parser::exception_type&) {
                detail::derive_syntax_fail(d, ex);
            }
        }
    }
    for (const auto& [name, ptr] : p.GetUsedVar())
        if (name == d.name)
            throw sectan::input_error("--derive '" + d.text + "': '" + d.name + "' is defined in terms of itself");
    return d;
}

/// Adds each derived column to every run of `data`, in order (later ones may use earlier
/// ones). A new `heading` or `wind` fills that optional column when the file has none; any
/// other new name becomes a channel (appended to channel_names).
inline void derive_columns(trial_data& data, const std::vector<derived_column>& cols) {
    const std::string src = data.source.empty() ? "" : data.source + ": ";
    for (const auto& d : cols) {
        const auto known = detail::derive_inputs(data);
        if (std::find(known.begin(), known.end(), d.name) != known.end())
            throw sectan::input_error(src + "--derive '" + d.text + "': '" + d.name +
                                      "' is already a column; name the derived column differently (columns: " +
                                      sectan::join_names(known) + ")");
        for (auto& r : data.runs) {
            mu::Parser p;
            std::vector<double> slot(known.size());
            std::vector<std::pair<const std::vector<double>*, double*>> bound;
            for (std::size_t k = 0; k < known.size(); ++k) {
                try { // a column muparser cannot name (e.g. "x.y") stays unknown to expressions
                    p.DefineVar(known[k], &slot[k]);
                } catch (const mu::Parser::exception_type&) {
                }
            }
            try {
                detail::setup_parser(p, d);
                (void)p.Eval(); // compiles; unknown names fail here
            } catch (const mu::Parser::exception_type& ex) {
                if (ex.GetCode() == mu::ecUNASSIGNABLE_TOKEN)
                    detail::derive_fail(d, std::size_t(std::max(ex.GetPos(), 0)),
                                        "unknown column '" + detail::leading_name(ex.GetToken()) + "' (columns: " + sectan::join_names(known) + ")",
                                        src);
                detail::derive_syntax_fail(d, ex, src);
            }
            for (const auto& [name, ptr] : p.GetUsedVar()) {
                const auto k = std::size_t(std::find(known.begin(), known.end(), name) - known.begin());
                bound.emplace_back(detail::derive_column_of(r, name), &slot[k]);
            }
            std::vector<double> out(r.size());
            for (std::size_t i = 0; i < r.size(); ++i) {
                for (auto& [col, v] : bound) *v = (*col)[i];
                out[i] = p.Eval();
                if (!std::isfinite(out[i])) {
                    std::string vals;
                    for (const auto& [name, ptr] : p.GetUsedVar()) vals += (vals.empty() ? "" : ", ") + name + " = " + detail::short_number(*ptr);
                    throw sectan::input_error(sectan::message(
                        src, "--derive '", d.text, "': run '", r.label, "', sample ", i + 1, " (t = ",
                        detail::short_number(r.t[i]), " s run-local, ", detail::short_number(r.t[i] + r.t_offset),
                        " s in the file): the result ", detail::short_number(out[i]),
                        " is not finite", vals.empty() ? "" : " (" + vals + ")"));
                }
            }
            if (d.name == "heading") r.heading = std::move(out);
            else if (d.name == "wind") r.wind = std::move(out);
            else r.channels[d.name] = std::move(out);
        }
        if (d.name == "heading") data.has_heading = true;
        else if (d.name == "wind") data.has_wind = true;
        else data.channel_names.push_back(d.name);
    }
}

/// Makes the column `name` (a channel, e.g. a derived one) the speed the surge model fits; it
/// leaves the channels. The file's `speed` column is dropped. "speed" changes nothing.
inline void select_speed(trial_data& data, const std::string& name) {
    if (name == "speed") return;
    const auto it = std::find(data.channel_names.begin(), data.channel_names.end(), name);
    if (it == data.channel_names.end())
        throw sectan::input_error((data.source.empty() ? "" : data.source + ": ") + "--speed '" + name +
                                  "' is not a channel of the data (channels: " +
                                  (data.channel_names.empty() ? "none" : sectan::join_names(data.channel_names)) +
                                  "; derive one with --derive NAME=EXPR)");
    data.channel_names.erase(it);
    for (auto& r : data.runs) {
        r.speed = std::move(r.channels.at(name));
        r.channels.erase(name);
    }
}

} // namespace sectan::diagnosis

// sectan::diagnosis: the verdict, decided once from the ranked candidates.
//
//   none        no significant span: the data stays within the noise of the nominal envelope;
//   unexplained no usable candidate, or the best removes less than
//               diagnose_options::explained_fraction of the held-out gap;
//   explained   otherwise, with the effects, parameters and the candidates that fit as well.
// The verdict rests on the best usable candidate without plausibility flags (a parameter at a
// bound or with a degenerate covariance, fit/evaluate.hpp); better-ranked flagged ones are named
// in the reason, never the verdict.
#pragma once

#include <sectan/diagnosis/data/noise.hpp>
#include <sectan/diagnosis/fit/ambiguity.hpp>
#include <sectan/diagnosis/fit/evaluate.hpp>
#include <sectan/diagnosis/fit/spans.hpp>
#include <sectan/diagnosis/pipeline/options.hpp>
#include <sectan/error.hpp>

#include <algorithm>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace sectan::diagnosis {

enum class verdict_status { none, unexplained, explained };

/// "none", "unexplained", "explained": the report's `verdict.status`.
[[nodiscard]] inline std::string to_string(verdict_status s) {
    switch (s) {
    case verdict_status::none: return "none";
    case verdict_status::unexplained: return "unexplained";
    case verdict_status::explained: return "explained";
    }
    throw sectan::invalid_argument(sectan::message("verdict_status ", int(s), " is not a status"));
}

struct diagnosis_verdict {
    verdict_status status = verdict_status::none;
    std::vector<std::string> effects;
    std::map<std::string, double> params;
    double shrink = 0;
    std::vector<std::vector<std::string>> ambiguous_with;
    std::size_t residual_spans = 0; ///< significant spans left by the verdict's candidate
    std::size_t candidate = 0;      ///< index in the ranking of the candidate the verdict rests on
    std::string reason;
};

namespace detail {

/// A threshold share in words: "half" (the wording at the default 0.5), else "60%".
[[nodiscard]] inline std::string share_words(double f) {
    return f == 0.5 ? std::string("half") : sectan::message(100 * f, "%");
}

/// The gap guard's verb: "halved" (at the default 0.5), else "cut to 60%".
[[nodiscard]] inline std::string gap_cut_words(double ratio) {
    return ratio == 0.5 ? std::string("halved") : "cut to " + share_words(ratio);
}

/// "added_mass (added_mass.k at_bound)" for the reason.
[[nodiscard]] inline std::string flagged_words(const candidate_result& c) {
    std::string ids, why;
    for (const auto& e : c.spec.ids()) ids += (ids.empty() ? "" : "+") + e;
    for (const auto& [k, f] : c.flags) why += (why.empty() ? "" : ", ") + k + " " + f;
    return ids + " (" + why + ")";
}

} // namespace detail

/// The verdict on `ranked` (best first) given the nominal spans; `residual_where` names where the
/// residual spans were counted when that is not obvious (" (on the data file)"); `preferred`
/// (an index in `ranked`: the structure search's chosen model) is used when usable and unflagged.
[[nodiscard]] inline diagnosis_verdict decide_verdict(const std::vector<gap_span>& spans,
                                                      const std::vector<candidate_result>& ranked,
                                                      const noise_estimate& noise, const diagnose_options& opt = {},
                                                      std::string_view residual_where = "",
                                                      std::size_t preferred = std::size_t(-1)) {
    diagnosis_verdict v;
    if (spans.empty()) {
        v.status = verdict_status::none;
        v.reason = "the measurement stays within the noise threshold of the nominal envelope";
        return v;
    }
    if (ranked.empty() || !ranked.front().usable) {
        v.status = verdict_status::unexplained;
        v.reason = "no candidate effect could be fitted";
        if (!ranked.empty() && !ranked.front().unusable_reason.empty()) {
            std::string ids;
            for (const auto& e : ranked.front().spec.ids()) ids += (ids.empty() ? "" : "+") + e;
            v.reason += " (best-ranked " + ids + ": " + ranked.front().unusable_reason + ")";
        }
        return v;
    }
    std::size_t b = 0;
    std::string passed;
    for (; b < ranked.size() && ranked[b].usable && ranked[b].flagged(); ++b)
        passed += (passed.empty() ? "" : ", ") + detail::flagged_words(ranked[b]);
    if (!passed.empty()) passed = "; not used (a parameter at its bound or with a degenerate covariance): " + passed;
    if (preferred < ranked.size() && ranked[preferred].usable && !ranked[preferred].flagged()) b = preferred;
    if (b == ranked.size() || !ranked[b].usable) {
        v.status = verdict_status::unexplained;
        v.reason = "every fitted candidate has a parameter at its bound or with a degenerate covariance" + passed;
        return v;
    }
    v.candidate = b;
    const auto& best = ranked[b];
    v.shrink = best.shrink;
    if (best.shrink < opt.explained_fraction) {
        v.status = verdict_status::unexplained;
        v.reason = "the best candidate removes less than " + detail::share_words(opt.explained_fraction) +
                   " of the held-out gap" + passed;
        return v;
    }
    v.status = verdict_status::explained;
    v.effects = best.spec.ids();
    const auto keys = best.spec.keys();
    for (std::size_t q = 0; q < keys.size(); ++q) v.params[keys[q]] = best.params[q];
    const double unit = noise.sigma * noise.sigma * noise.inflation();
    for (std::size_t j = 0; j < ranked.size(); ++j) {
        const auto& c = ranked[j];
        if (j != b && c.usable && !c.flagged() && c.shrink >= opt.explained_fraction && (c.heldout_rss - best.heldout_rss) / unit < opt.ambiguity_chi2)
            v.ambiguous_with.push_back(c.spec.ids());
    }
    v.reason = v.ambiguous_with.empty()
                   ? "the best candidate removes at least " + detail::share_words(opt.explained_fraction) +
                         " of the held-out gap"
                   : "explained, but other candidates fit the held-out data as well";
    v.reason += passed;
    v.residual_spans = best.residual_spans;
    if (best.residual_spans > 0)
        v.reason += sectan::message("; but ", best.residual_spans, " significant spans remain in its residual", residual_where,
                                            ": the explanation is incomplete (an effect outside the catalogue, or a confound)");
    return v;
}

/// `v` with the candidates that `a` finds ambiguous with the best of `ranked` added (explained
/// or unexplained alike), and the reason saying so.
[[nodiscard]] inline diagnosis_verdict with_ambiguity(diagnosis_verdict v, const std::vector<candidate_result>& ranked,
                                                      const ambiguity& a) {
    if (ranked.empty() || a.with.empty() || v.status == verdict_status::none) return v;
    if (v.candidate >= a.with.size()) return v;
    for (std::size_t j : a.with[v.candidate]) {
        if (ranked[j].flagged()) continue;
        const auto ids = ranked[j].spec.ids();
        if (std::find(v.ambiguous_with.begin(), v.ambiguous_with.end(), ids) == v.ambiguous_with.end())
            v.ambiguous_with.push_back(ids);
    }
    if (!v.ambiguous_with.empty()) {
        std::vector<std::string> names;
        for (const auto& ids : v.ambiguous_with) names.push_back(sectan::join_names(ids, "+"));
        v.reason += "; indistinguishable on this data from " + sectan::join_names(names) +
                    " (near-equal held-out gap and correlated force history, or equal held-out error)";
    }
    return v;
}

} // namespace sectan::diagnosis

// sectan::diagnosis: the recalibrated model of a diagnosis (`--model-out`), as a
// "sectan.surge_model/1" file (model/surge_file.hpp): the nominal model plus the verdict's
// effects and channel terms with their fitted parameters and standard errors. A verdict that is
// not `explained` exports the nominal model alone (its status says so in "verdict").
#pragma once

#include <sectan/diagnosis/model/maneuvering.hpp>
#include <sectan/diagnosis/model/priors.hpp>
#include <sectan/diagnosis/model/surge_file.hpp>
#include <sectan/diagnosis/pipeline/run.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace sectan::diagnosis {

/// What the result does not hold: how the data's columns were made (`--derive`, `--speed`).
struct model_out_info {
    std::vector<std::string> derived; ///< the --derive texts, in order
    std::string speed = "speed";      ///< the --speed column
};

[[nodiscard]] inline surge_model_file recalibrated_model(const diagnosis_result& r, const model_out_info& info = {}) {
    const auto& d = r.findings;
    surge_model_file m;
    m.nominal = d.model;
    const auto& v = r.verdict();
    if (v.status == verdict_status::explained) {
        const candidate_result* best = nullptr;
        for (const auto& c : d.candidates) {
            std::vector<std::string> ids;
            for (const auto& e : c.spec.effects) ids.push_back(e->id());
            if (ids == v.effects) {
                best = &c;
                break;
            }
        }
        if (!best) throw sectan::invalid_argument("recalibrated_model: the verdict's candidate is not in the ranking");
        std::size_t off = 0;
        auto stderr_at = [&](std::size_t q) { return q < best->stderr_params.size() ? best->stderr_params[q] : std::nan(""); };
        // A one-parameter term already exported (by a family or on its own) is one monomial: the
        // values add, and the error of the sum is not known without the covariance (null).
        auto add = [&](fitted_effect fe) {
            auto same = std::find_if(m.effects.begin(), m.effects.end(),
                                     [&](const fitted_effect& x) { return x.effect->id() == fe.effect->id(); });
            if (same == m.effects.end()) return m.effects.push_back(std::move(fe));
            same->value[0] += fe.value[0];
            same->stderr_value[0] = std::nan("");
        };
        for (const auto& e : best->spec.effects) {
            if (const auto* mm = dynamic_cast<const effects::maneuvering*>(&underlying(*e))) {
                // The family is a sum of channel terms (model/maneuvering.hpp): exported as those,
                // which the file format and the stepper know.
                const auto channel_terms = catalogue_with_channels();
                for (const auto& t : mm->terms()) {
                    add({channel_terms.resolve(t.id()), {best->params.at(off)}, {stderr_at(off)}});
                    ++off;
                }
                continue;
            }
            fitted_effect fe{e, {}, {}};
            for (std::size_t q = 0; q < e->size(); ++q, ++off) {
                fe.value.push_back(best->params.at(off));
                fe.stderr_value.push_back(stderr_at(off));
            }
            add(std::move(fe));
        }
    }
    std::vector<effect_ptr> used;
    for (const auto& fe : m.effects) used.push_back(fe.effect);
    m.inputs = needed_inputs(used);
    m.speed = info.speed;
    m.derived = info.derived;
    m.noise_sigma = d.noise.sigma;
    m.source = d.source;
    m.verdict = {{"status", to_string(v.status)}, {"effects", v.effects}, {"shrink", v.shrink},
                 {"residual_spans", v.residual_spans}, {"reason", v.reason}, {"heldout_method", r.heldout_method()}};
    return m;
}

/// The file's text (2-space JSON and a newline), for write_files.
[[nodiscard]] inline std::string surge_model_text(const surge_model_file& m) { return to_json(m).dump(2) + '\n'; }

} // namespace sectan::diagnosis

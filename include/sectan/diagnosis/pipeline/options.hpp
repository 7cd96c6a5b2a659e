// sectan::diagnosis: the pipeline's settings. The thresholds of the verdict, the pair rule and
// the spans are members here, and the texts quoting them ("half of the held-out gap", "at least
// 50% is needed", "< 2 stderr", span_threshold) are made from these values.
#pragma once

#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/fit/ambiguity.hpp>
#include <sectan/diagnosis/fit/discrepancy.hpp>
#include <sectan/diagnosis/fit/spans.hpp>
#include <sectan/diagnosis/model/effects.hpp>
#include <sectan/diagnosis/pipeline/bootstrap_settings.hpp>
#include <sectan/diagnosis/model/priors.hpp>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace sectan::diagnosis {

/// Settings of the leave-one-run-out diagnosis (diagnose()) and of its verdict.
struct diagnose_options {
    std::vector<std::string> effects; ///< ids to try; empty: the registry's defaults
    unsigned jobs = 1;
    std::function<void(std::size_t done, std::size_t total)> progress;
    span_settings spans;
    double explained_fraction = 0.5;  ///< held-out gap share the best candidate must remove for "explained"
    bool pairs = true;
    std::size_t pair_anchors = 2;     ///< pairs: each of the best singles with every other effect
    double pair_trigger_shrink = 0.9; ///< try pairs when the best single shrinks less
    double pair_gap_ratio = 0.5;      ///< a pair's held-out gap at most this times the best single's...
    double pair_delta_bic = 10;       ///< ...its BIC lower by this much...
    double pair_param_z = 2;          ///< ...and every parameter beyond this many standard errors
    double ambiguity_chi2 = 10;       ///< held-out RSS difference (in noise units) for "ambiguous"
    ambiguity_options ambiguity;      ///< the force-history rule (run_diagnosis only)
    double start_sigmas = 3;          ///< each run's start held within this many noise sigmas of the measured start
    double scale_factor = 1.5;        ///< warn when speeds/accelerations are off the model's scale by more
    std::size_t max_terms = 3;        ///< structure search (pipeline/select.hpp): models of up to this many terms; 1: no pairs
};

/// Settings of run_diagnosis(): the above plus what to try and where to validate.
struct diagnosis_options : diagnose_options {
    effect_registry registry = catalogue();
    /// Trials to validate on: candidates are fitted on the data and scored on these runs
    /// (`--holdout`); empty: leave-one-run-out.
    std::optional<trial_data> holdout;
    /// Keep what the screening (data/screen.hpp) finds, reporting it only (`--keep-outliers`).
    bool keep_outliers = false;
    /// Bootstrap of the verdict's candidate (`--bootstrap N --seed S`; pipeline/bootstrap.hpp).
    bootstrap_settings bootstrap;
    /// The non-parametric discrepancy fitted when the verdict is unexplained or leaves residual
    /// spans (fit/discrepancy.hpp; `--no-discrepancy`, `--discrepancy-segments`).
    discrepancy_settings discrepancy;
    /// Bounds, signs, fixed values per parameter key (`--priors`, model/priors.hpp).
    std::optional<parameter_priors> priors;
};

} // namespace sectan::diagnosis

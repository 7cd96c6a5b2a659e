// sectan-diagnose: sim-to-real gap diagnosis of trial data against a nominal model.
// Parses the flags, calls run_diagnosis, writes the report files.
#include "cli.hpp"

#include <sectan/diagnosis/diagnosis.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

int main(int argc, char** argv) {
    namespace dg = sectan::diagnosis;
    CLI::App app{"sectan-diagnose: where trial data departs from the nominal model, which catalogue effect "
                 "explains it, and how far the held-out gap shrinks"};
    std::string data_path, model_path, out_path, effects, channels, holdout_path, html_path;
    unsigned jobs = 1;
    bool quiet = false;
    app.add_option("--data", data_path, "trial data CSV (run,t,thrust,speed[,heading][,wind][,...])")->required();
    app.add_option("--model", model_path, "nominal model JSON {mass, d, l, thrust_factor}")->required();
    app.add_option("--out", out_path, "report JSON to write")->required();
    app.add_option("--effects", effects, "comma-separated effect ids to try (default: the whole catalogue)");
    app.add_option("--jobs", jobs, "fits run on this many threads")->check(CLI::Range(1u, 256u));
    app.add_option("--channels", channels,
                   "comma-separated columns to build force:... terms from (default: every extra numeric column)");
    bool speed_scaled = false;
    app.add_flag("--speed-scaled", speed_scaled,
                 "also x^2*speed^2 terms of every channel (forces scaling with the dynamic pressure)");
    app.add_option("--holdout", holdout_path,
                   "trial data CSV to validate on: held-out metrics from its runs instead of leave-one-run-out");
    app.add_option("--html", html_path, "self-contained HTML report to write (figures by gnuplot)");
    bool keep_outliers = false;
    app.add_flag("--keep-outliers", keep_outliers,
                 "keep the samples the screening finds (dropouts, spikes, frozen sensor, gaps); report them only");
    app.add_flag("--quiet", quiet, "no progress on stderr (errors only)");
    std::vector<std::string> derive;
    std::string speed = "speed";
    app.add_option("--derive", derive,
                   "NAME=EXPR: add a computed column to every run, before anything else (repeatable, in order; "
                   "e.g. u_b=speed*cos(heading deg)+v*sin(heading deg))")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    app.add_option("--speed", speed, "the column the surge model uses as speed (e.g. a derived one)");
    std::string model_out;
    app.add_option("--model-out", model_out,
                   "recalibrated model to write (JSON schema sectan.surge_model/1: nominal plus the verdict's effects)");
    std::size_t bootstrap = 200; // KVLCC2: 1.6-1.8x the CPU time of the diagnosis alone (docs/kvlcc2.md)
    std::uint64_t seed = 1;
    app.add_option("--bootstrap", bootstrap,
                   "resamples of the verdict's candidate (whole runs; moving blocks with one run) for "
                   "intervals beside the formal errors; 0: none")
        ->capture_default_str()
        ->check(CLI::Range(std::size_t(0), std::size_t(100000)));
    app.add_option("--seed", seed, "seed of the bootstrap's resamples (the report states it)")->capture_default_str();
    bool no_discrepancy = false;
    std::size_t discrepancy_segments = 20;
    app.add_flag("--no-discrepancy", no_discrepancy,
                 "skip the spline of what the verdict's model misses (fitted when unexplained or spans remain)");
    app.add_option("--discrepancy-segments", discrepancy_segments,
                   "B-spline segments of the discrepancy against speed (against time: twice this; default 20)")
        ->check(CLI::Range(std::size_t(4), std::size_t(200)));
    // MMG family and priors (model/maneuvering.hpp, model/priors.hpp)
    std::string maneuvering_cols, priors_path;
    app.add_option("--maneuvering-columns", maneuvering_cols,
                   "columns v,r,delta of the maneuvering / maneuvering4 effects (default v,r,delta)");
    app.add_option("--priors", priors_path, "JSON of parameter priors: {\"key\": {lower, upper, sign, fixed}}");
    std::size_t max_terms = 3; // structure search (pipeline/select.hpp)
    app.add_option("--max-terms", max_terms,
                   "structure search: models of up to this many terms (forward selection with a backward check, "
                   "one-standard-error rule; 1: singles only, 2: singles and pairs; at most 8)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        dg::silence_solver_log(); // failed fits are reported in the diagnosis' own words
        // Outputs first: a clash or an unwritable folder fails before any work, nothing written.
        dg::check_outputs({{"--out", out_path}, {"--html", html_path}, {"--model-out", model_out}},
                          {{"--data", data_path}, {"--model", model_path}, {"--holdout", holdout_path}, {"--priors", priors_path}});
        std::vector<dg::derived_column> derived; // syntax errors before any work
        for (const auto& d : derive) derived.push_back(dg::parse_derive(d));
        auto columns = [&](dg::trial_data t) {
            dg::derive_columns(t, derived);
            dg::select_speed(t, speed);
            return t;
        };
        dg::channel_term_options terms;
        terms.channels = sectan_diagnose::split_list(channels);
        terms.speed_scaled = speed_scaled;
        dg::diagnosis_options opt;
        opt.registry = dg::catalogue_with_channels(terms);
        dg::add_maneuvering(opt.registry, maneuvering_cols.empty()
                                              ? dg::maneuvering_columns{}
                                              : dg::parse_maneuvering_columns(sectan_diagnose::split_list(maneuvering_cols)));
        if (!priors_path.empty()) opt.priors = dg::read_priors(priors_path);
        for (const auto& id : sectan_diagnose::split_list(effects)) { // unknown ids fail before any work
            const auto e = opt.registry.resolve(id);
            if (std::find(opt.effects.begin(), opt.effects.end(), e->id()) == opt.effects.end())
                opt.effects.push_back(e->id()); // force:x^1 and force:x are one id
        }
        opt.jobs = jobs;
        opt.keep_outliers = keep_outliers;
        opt.bootstrap.resamples = bootstrap;
        opt.bootstrap.seed = seed;
        opt.discrepancy.enabled = !no_discrepancy;
        opt.discrepancy.speed.segments = discrepancy_segments;
        opt.discrepancy.time.segments = 2 * discrepancy_segments;
        if (max_terms < 1 || max_terms > 8) // here, not CLI::Range: its message takes two lines
            throw sectan::input_error(sectan::message("--max-terms ", max_terms, ": must be 1 to 8"));
        opt.max_terms = max_terms;
        const auto model = dg::read_model(model_path);
        const auto data = columns(dg::read_trial_csv(data_path));
        (void)dg::term_channels(data, terms); // unknown --channels fail before any work
        for (const auto& id : opt.effects) // and force:... ids naming no column
            if (dg::is_channel_term_id(id)) dg::check_term_columns(data, id);
        if (!holdout_path.empty()) opt.holdout = columns(dg::read_trial_csv(holdout_path));
        const bool bar = isatty(STDERR_FILENO);
        if (!quiet) opt.progress = bar ? decltype(opt.progress)(sectan_diagnose::progress_bar{})
                                       : decltype(opt.progress)(sectan_diagnose::progress_lines{});
        const auto result = dg::run_diagnosis(model, data, opt);
        if (opt.progress && bar) std::fprintf(stderr, "\n");
        std::vector<dg::output_file> files{{out_path, dg::to_json(result).dump(2) + '\n'}};
        if (!html_path.empty())
            files.emplace_back(html_path, dg::html_report(result, {.title = "sectan-diagnose: " + data_path}));
        if (!model_out.empty())
            files.emplace_back(model_out, dg::surge_model_text(dg::recalibrated_model(result, {derive, speed})));
        dg::write_files(files); // all, or none (the old files stay)
        dg::print_summary(result, std::cout);
        dg::print_maneuvering(result, std::cout);
        dg::print_prior_hits(result, std::cout);
    } catch (const std::exception& e) {
        std::cerr << "sectan-diagnose: error: " << e.what() << '\n';
        return 1;
    }
    return 0;
}

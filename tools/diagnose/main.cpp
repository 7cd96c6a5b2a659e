// sectan-diagnose: sim-to-real gap diagnosis of trial data against a nominal model.
// Parses the flags, calls run_diagnosis, writes the report files.
#include "cli.hpp"

#include <sectan/diagnosis/diagnosis.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <unistd.h>

int main(int argc, char** argv) {
    namespace dg = sectan::diagnosis;
    CLI::App app{"sectan-diagnose: where trial data departs from the nominal model, which catalogue effect "
                 "explains it, and how far the held-out gap shrinks"};
    std::string data_path, model_path, out_path, effects, channels, holdout_path, html_path;
    unsigned jobs = 1;
    app.add_option("--data", data_path, "trial data CSV (run,t,thrust,speed[,heading][,wind][,...])")->required();
    app.add_option("--model", model_path, "nominal model JSON {mass, d, l, thrust_factor}")->required();
    app.add_option("--out", out_path, "report JSON to write")->required();
    app.add_option("--effects", effects, "comma-separated effect ids to try (default: the whole catalogue)");
    app.add_option("--jobs", jobs, "fits run on this many threads")->check(CLI::Range(1u, 256u));
    app.add_option("--channels", channels,
                   "comma-separated columns to build force:... terms from (default: every extra numeric column)");
    app.add_option("--holdout", holdout_path,
                   "trial data CSV to validate on: held-out metrics from its runs instead of leave-one-run-out");
    app.add_option("--html", html_path, "self-contained HTML report to write (figures by gnuplot)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        dg::channel_term_options terms;
        terms.channels = sectan_diagnose::split_list(channels);
        dg::diagnosis_options opt;
        opt.registry = dg::catalogue_with_channels(terms);
        opt.effects = sectan_diagnose::split_list(effects);
        for (const auto& id : opt.effects) (void)opt.registry.resolve(id); // unknown ids fail before any work
        opt.jobs = jobs;
        const auto model = dg::read_model(model_path);
        const auto data = dg::read_trial_csv(data_path);
        (void)dg::term_channels(data, terms); // unknown --channels fail before any work
        if (!holdout_path.empty()) opt.holdout = dg::read_trial_csv(holdout_path);
        if (isatty(STDERR_FILENO)) opt.progress = sectan_diagnose::progress_bar{};
        const auto result = dg::run_diagnosis(model, data, opt);
        if (opt.progress) std::fprintf(stderr, "\n");
        dg::write_report(result, out_path);
        if (!html_path.empty()) dg::write_html_report(html_path, result, {.title = "sectan-diagnose: " + data_path});
        dg::print_summary(result, std::cout);
    } catch (const std::exception& e) {
        std::cerr << "sectan-diagnose: error: " << e.what() << '\n';
        return 1;
    }
    return 0;
}

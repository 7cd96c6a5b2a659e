// sectan-diagnose: sim-to-real gap diagnosis of trial data against a nominal model.
#include <sectan/diagnosis/fit/ambiguity.hpp>
#include <sectan/diagnosis/model/channels.hpp>
#include <sectan/diagnosis/data/csv.hpp>
#include <sectan/diagnosis/pipeline/diagnose.hpp>
#include <sectan/diagnosis/model/effects.hpp>
#include <sectan/diagnosis/fit/holdout.hpp>
#include <sectan/diagnosis/report/html.hpp>
#include <sectan/diagnosis/model/model.hpp>
#include <sectan/diagnosis/report/json.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {

std::vector<std::string> split_ids(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string id; std::getline(in, id, ',');)
        if (!id.empty()) out.push_back(id);
    return out;
}

/// Progress bar with ETA on stderr (only used when stderr is a terminal).
struct progress_bar {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    void operator()(std::size_t done, std::size_t total) const {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double frac = total ? double(done) / double(total) : 1.0;
        const int width = 30, filled = int(frac * width);
        const double eta = done ? el * double(total - done) / double(done) : 0.0;
        std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu fits, %.1f s, ETA %.1f s ", filled,
                     "##############################", width - filled, "", done, total, el, eta);
        std::fflush(stderr);
    }
};

} // namespace

int main(int argc, char** argv) {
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
        sectan::diagnosis::channel_term_options terms;
        terms.channels = sectan::diagnosis::split_list(channels);
        const auto registry = sectan::diagnosis::catalogue_with_channels(terms);
        sectan::diagnosis::diagnose_options opt;
        opt.effects = split_ids(effects);
        for (const auto& id : opt.effects) (void)registry.resolve(id); // unknown ids fail before any work
        opt.jobs = jobs;
        const auto model = sectan::diagnosis::read_model(model_path);
        const auto data = sectan::diagnosis::read_trial_csv(data_path);
        (void)sectan::diagnosis::term_channels(data, terms); // unknown --channels fail before any work
        std::optional<sectan::diagnosis::trial_data> holdout;
        if (!holdout_path.empty()) holdout = sectan::diagnosis::read_trial_csv(holdout_path);
        if (isatty(STDERR_FILENO)) opt.progress = progress_bar{};
        auto d = sectan::diagnosis::diagnose(model, data, registry, opt);
        if (opt.progress) std::fprintf(stderr, "\n");
        std::optional<sectan::diagnosis::holdout_summary> hs;
        if (holdout) hs = sectan::diagnosis::apply_holdout(d, model, *holdout, opt);
        const auto amb = sectan::diagnosis::find_ambiguity(d, model, data);
        sectan::diagnosis::apply_ambiguity(d, amb);
        auto report = sectan::diagnosis::to_json(d);
        sectan::diagnosis::add_ambiguity_json(report, d, amb);
        report["heldout_method"] = hs ? "holdout file" : "leave-one-run-out";
        if (hs) report["holdout"] = sectan::diagnosis::to_json(*hs);
        {
            std::ofstream f(out_path);
            if (!f) throw sectan::input_error(out_path + ": cannot open for writing");
            f << report.dump(2) << '\n';
        }
        if (!html_path.empty()) {
            sectan::diagnosis::html_options ho;
            ho.title = "sectan-diagnose: " + data_path;
            ho.ambiguous = &amb;
            if (hs) {
                ho.holdout = &*hs;
                ho.heldout_method = "holdout file " + holdout_path;
            }
            sectan::diagnosis::write_html_report(html_path, d, data, ho);
        }
        sectan::diagnosis::print_summary(d, std::cout);
        if (hs)
            std::cout << "held-out metrics from " << hs->runs.size() << " run(s) of " << holdout_path << '\n';
    } catch (const std::exception& e) {
        std::cerr << "sectan-diagnose: error: " << e.what() << '\n';
        return 1;
    }
    return 0;
}

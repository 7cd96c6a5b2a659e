// What the tools promise around the diagnosis: output files checked before any work and
// replaced only when complete (report/output.hpp); a model key given twice and a force term
// naming no column are errors; the pair count that fixes the progress total from the start is
// exact; no Ceres/glog line on stderr after silence_solver_log().
#include "diagnosis_catch.hpp"

#include <sectan/diagnosis/diagnosis.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

using namespace sectan::diagnosis;
namespace fs = std::filesystem;

namespace {

/// A fresh folder, removed at the end of the test case.
struct scratch {
    fs::path dir;
    scratch() {
        std::string t = (fs::temp_directory_path() / "sectan-output-XXXXXX").string();
        REQUIRE(::mkdtemp(t.data()));
        dir = t;
    }
    ~scratch() { fs::remove_all(dir); }
    [[nodiscard]] std::string operator/(const std::string& name) const { return (dir / name).string(); }
};

std::string read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Everything in the folder but the named files (temporaries left behind would show here).
std::size_t entries(const fs::path& dir) { return std::size_t(std::distance(fs::directory_iterator(dir), {})); }

template <class E, class F>
std::string error_of(F f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    return "<no error>";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

} // namespace

TEST_CASE("write_file replaces a file completely and keeps its permissions") {
    scratch s;
    const auto p = s / "r.json";
    write_file(p, "first\n");
    CHECK(read(p) == "first\n");
    ::chmod(p.c_str(), 0640);
    write_file(p, "second\n");
    CHECK(read(p) == "second\n");
    struct stat st {};
    REQUIRE(::stat(p.c_str(), &st) == 0);
    CHECK((st.st_mode & 0777) == 0640);
    CHECK(entries(s.dir) == 1);
}

TEST_CASE("a writer that fails part way leaves every old file and no temporary") {
    scratch s;
    const auto a = s / "a.json", b = s / "b.html";
    write_file(a, "old a\n");
    write_file(b, "old b\n");
    auto half = [](std::ostream& o) {
        o << "partial";
        throw std::runtime_error("interrupted");
    };
    CHECK_THROWS_AS(write_files({output_file(a, std::string("new a\n")), output_file(b, half)}), std::runtime_error);
    CHECK(read(a) == "old a\n");
    CHECK(read(b) == "old b\n");
    CHECK(entries(s.dir) == 2);
}

TEST_CASE("a device that refuses the bytes is an output_error and replaces nothing") {
    REQUIRE(fs::exists("/dev/full")); // Linux
    scratch s;
    const auto a = s / "a.json";
    write_file(a, "old\n");
    const auto e = error_of<output_error>([&] { write_files({{a, std::string("new\n")}, {"/dev/full", "x"}}); });
    CHECK(has(e, "/dev/full: write failed (No space left on device); no output file was replaced"));
    CHECK(read(a) == "old\n");
    CHECK(entries(s.dir) == 1);
    write_file("/dev/null", "discarded"); // a device that takes it is fine
}

TEST_CASE("check_outputs: inputs, each other, folders, before anything is written") {
    scratch s;
    write_file(s / "data.csv", "run,t,thrust,speed\n");
    const auto cwd = fs::current_path();
    fs::current_path(s.dir);
    const auto same_as_data = error_of<sectan::invalid_argument>(
        [&] { check_outputs({{"--out", "./data.csv"}}, {{"--data", s / "data.csv"}}); });
    fs::create_hard_link(s / "data.csv", s / "link.csv");
    const auto hard_link = error_of<sectan::invalid_argument>(
        [&] { check_outputs({{"--out", "link.csv"}}, {{"--data", "data.csv"}}); });
    const auto each_other = error_of<sectan::invalid_argument>(
        [&] { check_outputs({{"--out", "r.json"}, {"--html", s / "sub/../r.json"}}, {}); });
    fs::current_path(cwd);
    CHECK(has(same_as_data, "--out ./data.csv: is the --data file"));
    CHECK(has(hard_link, "--out link.csv: is the --data file"));
    CHECK(has(each_other, ": is also the --out file; give each output its own file"));
    CHECK(has(error_of<sectan::invalid_argument>([&] { check_outputs({{"--out", s / "none/r.json"}}, {}); }),
              "none' does not exist; create it or name another folder"));
    CHECK(has(error_of<sectan::invalid_argument>([&] { check_outputs({{"--out", s.dir.string()}}, {}); }),
              ": is a folder; name a file in it"));
    check_outputs({{"--out", s / "r.json"}, {"--html", ""}}, {{"--data", s / "data.csv"}, {"--holdout", ""}});
    CHECK(entries(s.dir) == 2); // the probe left nothing behind
}

TEST_CASE("a model file with a key given twice is refused, naming the key") {
    scratch s;
    write_file(s / "m.json", R"({"mass": 1e7, "d": 15625, "l": 2, "thrust_factor": 1, "d": 20000})");
    CHECK(has(error_of<sectan::input_error>([&] { (void)read_model(s / "m.json"); }),
              "m.json: key 'd' appears twice in one object"));
    write_file(s / "ok.json", R"({"mass": 1e7, "d": 15625, "l": 2, "thrust_factor": 1, "note": {"d": 1}})");
    CHECK(read_model(s / "ok.json").d == 15625);
}

TEST_CASE("a force term naming no column is an error before any work, listing the columns") {
    trial_data d;
    d.source = "f.csv";
    d.channel_names = {"v"};
    run_data r;
    r.label = "a";
    r.t = {0, 1};
    r.thrust = r.speed = {1, 1};
    r.channels["v"] = {0, 1};
    d.runs.push_back(r);
    CHECK_NOTHROW(check_term_columns(d, "force:v*speed^2"));
    CHECK(has(error_of<sectan::input_error>([&] { check_term_columns(d, "force:v*V"); }),
              "f.csv: effect id 'force:v*V' names column 'V', which run 'a' does not have (columns: v, thrust; and "
              "speed, the simulated speed)"));
}

TEST_CASE("max_pairs is the number of pairs pair_specs forms, so the progress total never grows") {
    const auto reg = catalogue();
    std::vector<effect_ptr> usable;
    for (const char* id : {"current", "added_mass", "engine_lag", "time_delay", "thrust_scale"})
        usable.push_back(reg.resolve(id));
    for (std::size_t n = 1; n <= usable.size(); ++n)
        for (std::size_t anchors = 0; anchors <= n + 1; ++anchors) {
            std::vector<candidate_result> singles(n);
            for (std::size_t k = 0; k < n; ++k) {
                singles[k].usable = true;
                singles[k].spec.effects = {usable[k]};
            }
            const std::vector<effect_ptr> pool(usable.begin(), usable.begin() + std::ptrdiff_t(n));
            CHECK(detail::pair_specs(singles, pool, anchors).first.size() == detail::max_pairs(n, anchors));
        }
}

namespace {

/// A cost whose value is finite and whose derivative is NaN: Ceres warns about it through glog.
struct nan_jacobian : ceres::SizedCostFunction<1, 1> {
    bool Evaluate(double const* const* x, double* r, double** j) const override {
        r[0] = x[0][0] - 1;
        if (j && j[0]) j[0][0] = NAN;
        return true;
    }
};

/// Solves the NaN-Jacobian problem with stderr sent to a file; returns what was written there.
std::string stderr_of_failing_fit(const scratch& s) {
    std::fflush(stderr);
    const int saved = ::dup(2);
    const auto path = s / "stderr.txt";
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(fd, 2);
    double x = 0;
    ceres::Problem problem;
    problem.AddResidualBlock(new nan_jacobian, nullptr, &x);
    ceres::Solver::Options o;
    o.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(o, &problem, &summary);
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    ::close(fd);
    return read(path);
}

} // namespace

TEST_CASE("silence_solver_log keeps Ceres' glog warnings off stderr") {
    scratch s;
    const int before = FLAGS_minloglevel;
    FLAGS_minloglevel = google::GLOG_INFO;
    CHECK(has(stderr_of_failing_fit(s), "Error in evaluating the ResidualBlock")); // the line the tools must not show
    silence_solver_log();
    CHECK(stderr_of_failing_fit(s).empty());
    FLAGS_minloglevel = before;
}

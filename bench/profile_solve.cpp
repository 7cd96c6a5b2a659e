// A fixed workload for instruction-count profiles (valgrind --tool=callgrind counts instructions,
// not seconds: repeatable whatever else the machine does). Not a timing benchmark.
//
//   valgrind --tool=callgrind build/bench/bench/sectan_profile_solve example1 1e-4 20
//   valgrind --tool=callgrind build/bench/bench/sectan_profile_solve ship 1e-4 30
//
// example1: y' + y^2 = t^2 + 1, y(0) = 4 on [0, 4], then lower/upper at 40 times; ship: the
// six-order engine run of bench/workloads.hpp, solve only (no outputs).
#include "workloads.hpp"

#include <sectan/sectan.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s example1|ship WIDTH_TOL SOLVES\n", argv[0]);
        return 2;
    }
    const std::string which = argv[1];
    sectan::options o;
    o.width_tol = std::atof(argv[2]);
    const int solves = std::atoi(argv[3]);
    double sink = 0;
    std::size_t segments = 0;
    for (int i = 0; i < solves; ++i) {
        if (which == "example1") {
            using w = sectan_bench::example1;
            const auto s = sectan::solve(w::resistance(), w::forcing(), w::t0, w::y0, w::t_end, o);
            const Eigen::ArrayXd ts = Eigen::ArrayXd::LinSpaced(40, 0.1, 4.0);
            sink += s.lower(ts).sum() + s.upper(ts).sum() + s.max_width();
            segments = s.segments(sectan::bound::lower).size() + s.segments(sectan::bound::upper).size();
        } else if (which == "ship") {
            const sectan_bench::ship_run w;
            const auto s = sectan::solve(w.resistance(), w.forcing(), 0.0, w.y0(), w.t_end(), o);
            sink += s.max_width();
            segments = s.segments(sectan::bound::lower).size() + s.segments(sectan::bound::upper).size();
        } else {
            std::fprintf(stderr, "unknown workload '%s' (example1 or ship)\n", which.c_str());
            return 2;
        }
    }
    std::printf("%s width_tol %s: %d solves, %zu segments, checksum %.17g\n", which.c_str(), argv[2], solves, segments, sink);
}

// The C++ side of bench/python/bench_solve.py: solve + 3,600 evaluations of both bounds (array
// path), the median of `reps` repetitions in microseconds. Built by bench_solve.py with -O3.
#include <sectan/sectan.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
    const int reps = argc > 1 ? std::atoi(argv[1]) : 200;
    sectan::options o;
    o.width_tol = 1e-3;
    Eigen::ArrayXd ts = Eigen::ArrayXd::LinSpaced(3600, 0.0, 4.0);
    const sectan::forcing::piecewise_constant<double> orders{{0.0, 1.0, 2.5}, {2.0, 0.5, 3.0}};
    for (int which = 0; which < 2; ++which) {
        std::vector<double> us;
        double sink = 0;
        for (int k = 0; k < reps; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            if (which == 0) {
                auto sol = sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, o);
                sink += sol.lower(ts).sum() + sol.upper(ts).sum();
            } else {
                auto sol = sectan::solve(sectan::power_law{0.5, 2.0}, orders, 0.0, 1.0, 4.0, o);
                sink += sol.lower(ts).sum() + sol.upper(ts).sum();
            }
            us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
        }
        std::nth_element(us.begin(), us.begin() + reps / 2, us.end());
        std::printf("%s %.3f %g\n", which == 0 ? "polynomial" : "engine_orders", us[static_cast<std::size_t>(reps / 2)], sink);
    }
}

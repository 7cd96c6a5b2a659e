// The C++ side of python/tests/test_core.py's bit-for-bit comparisons: the same calls as the
// test makes in Python, every value printed as a hex float, one "name value..." line per case.
#include <sectan/sectan.hpp>
#include <sectan/stepper.hpp>

#include <cstdio>
#include <vector>

namespace {
void print(const char* name, const std::vector<double>& v) {
    std::printf("%s", name);
    for (double x : v) std::printf(" %a", x);
    std::printf("\n");
}
std::vector<double> times(double t0, double t1, int n) {
    std::vector<double> t(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) t[static_cast<std::size_t>(i)] = t0 + (t1 - t0) * i / (n - 1);
    return t;
}
template <class S>
void both(const char* name, const S& sol, const std::vector<double>& ts) {
    std::vector<double> lo, hi;
    for (double t : ts) lo.push_back(sol.lower(t)), hi.push_back(sol.upper(t));
    lo.push_back(sol.max_width());
    std::string n(name);
    print((n + ".lower").c_str(), lo);
    print((n + ".upper").c_str(), hi);
}
} // namespace

int main() {
    sectan::options o;
    o.width_tol = 1e-3;
    const auto ts = times(0.0, 4.0, 41);
    // the README's quickstart, forcing as a callable
    both("quickstart", sectan::solve(sectan::power_law{1.0, 2.0}, [](double t) { return t * t + 1; }, 0.0, 4.0, 4.0, o), ts);
    both("polynomial", sectan::solve(sectan::power_law{1.0, 2.0}, sectan::forcing::polynomial<double>{{1.0, 0.0, 1.0}}, 0.0, 4.0, 4.0, o), ts);
    both("pwconst", sectan::solve(sectan::power_law{0.5, 2.0}, sectan::forcing::piecewise_constant<double>{{0.0, 1.0, 2.5}, {2.0, 0.5, 3.0}}, 0.0, 1.0, 4.0, o), ts);
    both("pwlinear", sectan::solve(sectan::signed_power_law{0.5, 2.0}, sectan::forcing::piecewise_linear<double>{{0.0, 2.0, 4.0}, {1.0, -1.0, 2.0}}, 0.0, 0.5, 4.0, o), ts);
    both("powersum", sectan::solve(sectan::power_sum<double>{{0.1, 1.0}, {0.5, 2.0}}, sectan::forcing::constant<double>{2.0}, 0.0, 0.0, 4.0, o), ts);
    sectan::stepper st(sectan::power_law{0.05, 2.0}, 1.0, o);
    std::vector<double> lo, hi;
    for (int i = 0; i < 200; ++i) {
        st.step(0.1, 0.3 + 0.2 * ((i / 50) % 2));
        lo.push_back(st.lower()), hi.push_back(st.upper());
    }
    print("stepper.lower", lo);
    print("stepper.upper", hi);
}

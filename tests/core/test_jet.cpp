// Autodiff through the engine: sectan::solve and sectan::stepper with T = ceres::Jet give the
// derivatives of the bracket with respect to the resistance and forcing parameters. With explicit
// edges the partition does not depend on the parameters, so the bracket is a smooth function of
// them between switching times and central differences of double solves are the reference.
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp>
#include <sectan/stepper.hpp>

#include <ceres/jet.h>

#include <cmath>
#include <vector>

namespace {

using jet = ceres::Jet<double, 2>;

sectan::options edges(std::vector<double> e) {
    sectan::options o;
    o.edges = std::move(e);
    return o;
}

/// mid(t) of y' + d y^2 = c (t^2 + 1) (Example 1 scaled), y(0) = 4, at the given times.
template <class T>
std::vector<T> example_mid(T d, T c, const std::vector<double>& ts, const sectan::options& o) {
    const sectan::power_law<T> r{d, T(2.0)};
    const sectan::forcing::polynomial<T> f{{c, T(0.0), c}};
    const auto sol = sectan::solve(r, f, T(0.0), T(4.0), T(4.0), o);
    std::vector<T> out;
    for (const double t : ts) out.push_back(sol.mid(T(t)));
    return out;
}

/// The ship's speed bracket midpoint after stepping engine orders (constant forcing per step:
/// the closed-form crossing time), with d and the thrust scale as parameters.
template <class T>
std::vector<T> ship_mid(T d, T thrust, const std::vector<double>& ts, const sectan::options& o) {
    auto st = sectan::stepper(sectan::power_law<T>{d, T(2.0)}, T(0.5), o);
    std::vector<T> out;
    double t = 0;
    for (const double t_out : ts) {
        while (t < t_out - 1e-12) {
            st.step(T(1.0), thrust * T(t < 300 ? 1.0 : 0.4));
            t += 1;
        }
        out.push_back(st.mid());
    }
    return out;
}

template <class F>
void check_against_differences(F&& model, double p0, double p1, const std::vector<double>& ts) {
    const auto j = model(jet(p0, 0), jet(p1, 1), ts);
    const auto v = model(p0, p1, ts);
    for (std::size_t i = 0; i < ts.size(); ++i) CHECK(std::abs(j[i].a - v[i]) <= 1e-12 * std::abs(v[i])); // the value part
    for (int k = 0; k < 2; ++k) {
        const double h = 1e-6 * (k == 0 ? p0 : p1);
        const auto plus = model(k == 0 ? p0 + h : p0, k == 1 ? p1 + h : p1, ts);
        const auto minus = model(k == 0 ? p0 - h : p0, k == 1 ? p1 - h : p1, ts);
        double worst = 0, scale = 0;
        for (std::size_t i = 0; i < ts.size(); ++i) {
            const double fd = (plus[i] - minus[i]) / (2 * h);
            worst = std::max(worst, std::abs(fd - j[i].v[k]));
            scale = std::max(scale, std::abs(fd));
        }
        INFO("parameter " << k << ": worst |jet - central difference| = " << worst << " of " << scale);
        CHECK(scale > 0);
        CHECK(worst <= 1e-6 * scale);
    }
}

} // namespace

TEST_CASE("ceres::Jet through sectan::solve: d mid / d(d, c) equal central differences", "[core][jet]") {
    const auto o = edges({1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0});
    const std::vector<double> ts{0.3, 0.8, 1.5, 2.5, 3.9};
    check_against_differences([&](auto d, auto c, const std::vector<double>& t) { return example_mid(d, c, t, o); }, 1.0, 1.0, ts);
}

TEST_CASE("ceres::Jet through sectan::stepper: engine orders, derivatives equal central differences", "[core][jet]") {
    std::vector<double> e;
    for (int i = 0; i <= 40; ++i) e.push_back(0.25 * i);
    const auto o = edges(e);
    const std::vector<double> ts{50, 200, 299, 450, 600};
    check_against_differences([&](auto d, auto f, const std::vector<double>& t) { return ship_mid(d, f, t, o); }, 4.3e-4, 0.02, ts);
}

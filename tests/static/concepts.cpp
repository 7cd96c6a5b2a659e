// Compile-time checks of the core's concepts and vocabulary types (as mp-units' test/static):
// this test passes by compiling. The one runtime TEST_CASE only repeats a few of the checks with
// STATIC_REQUIRE so that Catch2 has something to report.
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp>

#include <cmath>
#include <string>
#include <type_traits>

namespace {

namespace sf = sectan::forcing;

// ---- resistances --------------------------------------------------------------------------
struct exp_drag { // the minimal user resistance of the docs
    double value(double y) const { return std::expm1(y); }
    double derivative(double y) const { return std::exp(y); }
    sectan::curvature curvature_on(double, double) const { return sectan::curvature::convex; }
};
struct no_derivative {
    double value(double y) const { return y * y; }
    sectan::curvature curvature_on(double, double) const { return sectan::curvature::convex; }
};
struct no_value {
    double derivative(double y) const { return 2 * y; }
    sectan::curvature curvature_on(double, double) const { return sectan::curvature::convex; }
};
struct no_curvature {
    double value(double y) const { return y * y; }
    double derivative(double y) const { return 2 * y; }
};
struct curvature_as_bool { // the curvature must be a sectan::curvature, not a truth value
    double value(double y) const { return y * y; }
    double derivative(double y) const { return 2 * y; }
    bool curvature_on(double, double) const { return true; }
};
struct non_const_value { // members must be callable on a const resistance
    double value(double y) { return y * y; }
    double derivative(double y) const { return 2 * y; }
    sectan::curvature curvature_on(double, double) const { return sectan::curvature::convex; }
};
struct string_value {
    std::string value(double) const { return "fast"; }
    double derivative(double y) const { return 2 * y; }
    sectan::curvature curvature_on(double, double) const { return sectan::curvature::convex; }
};

static_assert(sectan::Resistance<sectan::power_law<double>>);
static_assert(sectan::Resistance<sectan::power_law<long double>, long double>);
static_assert(sectan::Resistance<sectan::power_law<float>, float>);
static_assert(sectan::Resistance<sectan::signed_power_law<double>>);
static_assert(sectan::Resistance<sectan::power_sum<double>>);
static_assert(sectan::Resistance<exp_drag>);
static_assert(sectan::Resistance<const exp_drag>);
static_assert(!sectan::Resistance<no_derivative>, "a type missing derivative() must not model Resistance");
static_assert(!sectan::Resistance<no_value>);
static_assert(!sectan::Resistance<no_curvature>);
static_assert(!sectan::Resistance<curvature_as_bool>);
static_assert(!sectan::Resistance<non_const_value>);
static_assert(!sectan::Resistance<string_value>);
static_assert(!sectan::Resistance<int>);
static_assert(!sectan::Resistance<double (*)(double)>);

// CTAD of the pinned API: sectan::power_law{1.0, 2.0}.
static_assert(std::is_same_v<decltype(sectan::power_law{1.0, 2.0}), sectan::power_law<double>>);
static_assert(std::is_same_v<decltype(sectan::power_law{1.0L, 2.0L}), sectan::power_law<long double>>);
static_assert(std::is_same_v<decltype(sectan::signed_power_law{1.0, 2.0}), sectan::signed_power_law<double>>);
static_assert(std::is_aggregate_v<sectan::power_law<double>>);
static_assert(std::is_aggregate_v<sectan::power_term<double>>);

// The curvature vocabulary.
static_assert(std::is_enum_v<sectan::curvature>);
static_assert(sectan::curvature::convex != sectan::curvature::concave);
static_assert(sectan::curvature::linear != sectan::curvature::mixed);

// ---- forcing --------------------------------------------------------------------------------
auto lambda = [](double t) { return t * t + 1; };
auto string_lambda = [](std::string) { return 1.0; };
double free_function(double t) { return t; }

static_assert(sectan::ForcingModel<sf::constant<double>>);
static_assert(sectan::ForcingModel<sf::polynomial<double>>);
static_assert(sectan::ForcingModel<sf::sinusoid<double>>);
static_assert(sectan::ForcingModel<sf::exponential<double>>);
static_assert(sectan::ForcingModel<sf::piecewise_constant<double>>);
static_assert(sectan::ForcingModel<sf::piecewise_linear<double>>);
static_assert(sectan::ForcingModel<sf::sampled<double>>);
static_assert(sectan::ForcingModel<sf::constant<long double>>);
static_assert(!sectan::ForcingModel<decltype(lambda)>, "a plain callable has no closed-form response");
static_assert(!sectan::ForcingModel<double>);

static_assert(sectan::Forcing<sf::sinusoid<double>>);
static_assert(sectan::Forcing<decltype(lambda)>);
static_assert(sectan::Forcing<double (*)(double)>);
static_assert(sectan::Forcing<decltype(&free_function)>);
static_assert(!sectan::Forcing<decltype(string_lambda)>);
static_assert(!sectan::Forcing<int>);
static_assert(!sectan::Forcing<std::string>);

// The optional enclosures of F' and F'': a range<T> of the model's scalar, nothing else.
struct ramp_with_slopes {
    using scalar_type = double;
    double operator()(double t) const { return t; }
    double response(double, double, double) const { return 0.0; }
    sectan::range<double> range_on(double t1, double t2) const { return {t1, t2}; }
    double next_break(double) const { return 1e300; }
    double band(double) const { return 0.0; }
    sectan::range<double> derivative_range_on(double, double) const { return {1.0, 1.0}; }
    sectan::range<double> second_derivative_range_on(double, double) const { return {0.0, 0.0}; }
};
struct slope_as_number : ramp_with_slopes {
    double derivative_range_on(double, double) const { return 1.0; }
};
struct slope_of_other_scalar : ramp_with_slopes {
    sectan::range<float> derivative_range_on(double, double) const { return {1.0f, 1.0f}; }
};
static_assert(sectan::ForcingModel<ramp_with_slopes>);
static_assert(sectan::HasDerivativeRange<ramp_with_slopes>);
static_assert(sectan::HasSecondDerivativeRange<ramp_with_slopes>);
static_assert(!sectan::HasDerivativeRange<slope_as_number>, "an enclosure is a range, not a number");
static_assert(!sectan::HasDerivativeRange<slope_of_other_scalar>);
static_assert(!sectan::HasDerivativeRange<sf::polynomial<double>>, "the library's models are dispatched, not members");

// Sums with + and scalings with * keep the closed forms (they are ForcingModels again).
using sum_t = decltype(sf::constant{1.0} + sf::sinusoid{2.0, 3.0});
static_assert(std::is_same_v<sum_t, sf::sum<sf::constant<double>, sf::sinusoid<double>>>);
static_assert(sectan::ForcingModel<sum_t>);
using scaled_t = decltype(2.0 * sf::exponential{1.0, -1.0});
static_assert(std::is_same_v<scaled_t, sf::scaled<sf::exponential<double>>>);
static_assert(std::is_same_v<decltype(sf::exponential{1.0, -1.0} * 2.0), scaled_t>);
static_assert(sectan::ForcingModel<decltype(sf::constant{1.0} + 2.0 * (sf::sinusoid{1.0, 1.0} + sf::exponential{1.0, 0.5}))>);
static_assert(std::is_same_v<decltype(sf::sinusoid{1.0, 2.0, 0.5}), sf::sinusoid<double>>);
static_assert(std::is_same_v<decltype(sf::constant{1.0}), sf::constant<double>>);
// No + between a model and a plain callable (it would silently lose the closed form).
template <class A, class B>
concept addable = requires(A a, B b) { a + b; };
static_assert(!addable<sf::constant<double>, decltype(lambda)>);

// ---- lines --------------------------------------------------------------------------------
static_assert(sectan::line<double>{5.0, -4.0}(1.0) == 1.0); // (2.3) at y = 1: constexpr
static_assert(sectan::line<double>{5.0, -6.25}(2.5) == 6.25);
static_assert(std::is_base_of_v<sectan::line<double>, sectan::secant<double>>);
static_assert(std::is_base_of_v<sectan::line<double>, sectan::tangent<double>>);
static_assert(std::is_constructible_v<sectan::bracket<double>, sectan::power_law<double>, double, double>);
static_assert(!std::is_constructible_v<sectan::bracket<double>, no_derivative, double, double>);

// ---- solve --------------------------------------------------------------------------------
static_assert(std::is_aggregate_v<sectan::options>);
template <class R, class F>
concept solvable = requires(const R& r, const F& f, sectan::options o) { sectan::solve(r, f, 0.0, 1.0, 2.0, o); };
static_assert(solvable<sectan::power_law<double>, decltype(lambda)>);
static_assert(solvable<exp_drag, sf::sinusoid<double>>);
static_assert(!solvable<no_derivative, decltype(lambda)>, "solve is constrained on Resistance");
static_assert(!solvable<curvature_as_bool, decltype(lambda)>);
static_assert(!solvable<sectan::power_law<double>, decltype(string_lambda)>, "solve is constrained on Forcing");

using sol_t = decltype(sectan::solve(sectan::power_law{1.0, 2.0}, lambda, 0.0, 4.0, 4.0));
// A plain callable is solved through its resampled model; a model is kept as it is.
static_assert(std::is_same_v<sol_t, sectan::solution<double, sf::sampled<double>>>);
static_assert(std::is_same_v<decltype(sectan::solve(sectan::power_law{1.0, 2.0}, sf::constant{1.0}, 0.0, 4.0, 4.0)),
                             sectan::solution<double, sf::constant<double>>>);
static_assert(std::is_same_v<decltype(std::declval<const sol_t&>().lower(0.5)), double>);
static_assert(std::is_same_v<decltype(std::declval<const sol_t&>().upper(std::declval<Eigen::ArrayXd>())),
                             Eigen::Array<double, Eigen::Dynamic, 1>>);
static_assert(std::is_same_v<decltype(sectan::solve(sectan::power_law<long double>{1.0L, 2.0L}, sf::constant<long double>{1.0L}, 0.0L, 1.0L, 2.0L)
                                          .lower(0.5L)),
                             long double>);
static_assert(std::is_aggregate_v<sectan::segment<double>>);
static_assert(std::is_aggregate_v<sectan::switch_event<double>>);

// ---- errors -------------------------------------------------------------------------------
static_assert(std::is_base_of_v<sectan::error, sectan::invalid_argument>);
static_assert(std::is_base_of_v<std::invalid_argument, sectan::invalid_argument>);
static_assert(std::is_base_of_v<std::invalid_argument, sectan::curvature_error>);
static_assert(std::is_base_of_v<std::runtime_error, sectan::forcing_error>);
static_assert(std::is_base_of_v<std::runtime_error, sectan::domain_error>);
static_assert(std::is_base_of_v<std::runtime_error, sectan::blow_up_error>);
static_assert(std::is_base_of_v<sectan::error, sectan::solver_error>);
static_assert(std::is_base_of_v<sectan::error, sectan::input_error>);
static_assert(std::is_abstract_v<sectan::error>);


// ---- optional members (sectan/concepts.hpp): detected where present, absent elsewhere
static_assert(sectan::HasDomainMin<sectan::power_law<double>> && !sectan::HasDomainMin<exp_drag>);
static_assert(sectan::HasSplitPoints<sectan::signed_power_law<double>> && !sectan::HasSplitPoints<exp_drag>);
static_assert(sectan::HasTangentPoint<sectan::power_law<double>> && !sectan::HasTangentPoint<exp_drag>);
static_assert(sectan::HasSecondDerivative<sectan::power_law<double>> && !sectan::HasSecondDerivative<exp_drag>);
static_assert(sectan::HasSecondDerivativeBound<sectan::power_sum<double>> && !sectan::HasSecondDerivativeBound<exp_drag>);
static_assert(sectan::HasValidate<sectan::power_law<double>> && !sectan::HasValidate<exp_drag>);
static_assert(sectan::PiecewiseConstantForcing<sf::piecewise_constant<double>> && sectan::PiecewiseConstantForcing<sf::constant<double>>);
static_assert(!sectan::PiecewiseConstantForcing<sf::polynomial<double>> && !sectan::PiecewiseConstantForcing<sf::piecewise_linear<double>>);
static_assert(sectan::LocalizableForcing<sf::piecewise_linear<double>> && sectan::LocalizableForcing<sf::polynomial<double>>);
static_assert(!sectan::LocalizableForcing<sf::constant<double>> && !sectan::LocalizableForcing<sf::sinusoid<double>>);
// The enclosure type of the ForcingModel contract is public.
static_assert(std::is_same_v<decltype(sf::constant<double>{1.0}.range_on(0.0, 1.0)), sectan::range<double>>);
// A solution is built by solve only (private state, detail::solution_builder): no public
// constructor, and its fields cannot be reached.
static_assert(!std::is_constructible_v<sectan::solution<double, sf::constant<double>>, sf::constant<double>, double, double>);
template <class S>
concept exposes_fields = requires(S s) { s.lower_; };
static_assert(!exposes_fields<sectan::solution<double, sf::constant<double>>>);

} // namespace

TEST_CASE("static: the concept checks of this file compiled", "[static]") {
    STATIC_REQUIRE(sectan::Resistance<sectan::power_law<double>>);
    STATIC_REQUIRE_FALSE(sectan::Resistance<no_derivative>);
    STATIC_REQUIRE(sectan::Forcing<decltype(lambda)>);
    STATIC_REQUIRE_FALSE(sectan::ForcingModel<decltype(lambda)>);
}

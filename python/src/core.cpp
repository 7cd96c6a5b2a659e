// sectan._core: the core library in Python (nanobind). Python-facing names and docstrings here;
// the package (python/sectan/__init__.py) re-exports them. Every call into the engine runs with
// the GIL released; a Python callable used as forcing is resampled once, and only its calls
// take the GIL back.
#include <sectan/fleet.hpp>
#include <sectan/local_models.hpp>
#include <sectan/sectan.hpp>
#include <sectan/stepper.hpp>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using power_law = sectan::power_law<double>;
using signed_power_law = sectan::signed_power_law<double>;
using power_sum = sectan::power_sum<double>;
namespace fc = sectan::forcing;

using in_array = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
using out_array = nb::ndarray<nb::numpy, double>;

/// A numpy array of the given shape that owns `data` (allocated with new[]).
out_array owned(double* data, std::vector<std::size_t> shape) {
    nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
    return out_array(data, shape.size(), shape.data(), owner);
}
std::vector<std::size_t> shape_of(const in_array& a) {
    std::vector<std::size_t> s(a.ndim());
    for (std::size_t i = 0; i < a.ndim(); ++i) s[i] = a.shape(i);
    return s;
}
std::string repr_number(double x) {
    std::ostringstream o;
    o.precision(17);
    o << x;
    return o.str();
}

// ---- resistances and forcings: dispatch from a Python object to the C++ type --------------------
template <class Fn>
decltype(auto) with_resistance(nb::handle r, Fn&& fn) {
    if (nb::isinstance<power_law>(r)) return fn(nb::cast<const power_law&>(r));
    if (nb::isinstance<signed_power_law>(r)) return fn(nb::cast<const signed_power_law&>(r));
    if (nb::isinstance<power_sum>(r)) return fn(nb::cast<const power_sum&>(r));
    throw nb::type_error("resistance must be sectan.PowerLaw, sectan.SignedPowerLaw or sectan.PowerSum");
}

// ---- solution: one Python class over the solutions of every forcing type ------------------------
struct solution_api {
    virtual ~solution_api() = default;
    virtual double eval(sectan::bound b, double t) const = 0;
    virtual void eval_many(sectan::bound b, const double* ts, std::size_t n, double* out) const = 0;
    virtual double t0() const = 0;
    virtual double t_end() const = 0;
    virtual double max_width() const = 0;
    virtual std::size_t segments(sectan::bound b) const = 0;
    virtual std::size_t switches() const = 0;
    virtual std::vector<sectan::local_model<double>> local_models() const = 0;
    virtual nb::tuple state() const = 0; // Solution.__getstate__
};
template <class F>
struct solution_of final : solution_api {
    explicit solution_of(sectan::solution<double, F> s) : sol(std::move(s)) {}
    double eval(sectan::bound b, double t) const override { return b == sectan::bound::lower ? sol.lower(t) : sol.upper(t); }
    void eval_many(sectan::bound b, const double* ts, std::size_t n, double* out) const override {
        const Eigen::Map<const Eigen::ArrayXd> in(ts, static_cast<Eigen::Index>(n));
        Eigen::Map<Eigen::ArrayXd>(out, static_cast<Eigen::Index>(n)) = b == sectan::bound::lower ? sol.lower(in) : sol.upper(in);
    }
    double t0() const override { return sol.t0(); }
    double t_end() const override { return sol.t_end(); }
    double max_width() const override { return sol.max_width(); }
    std::size_t segments(sectan::bound b) const override { return sol.segments(b).size(); }
    std::size_t switches() const override { return sol.switches().size(); }
    std::vector<sectan::local_model<double>> local_models() const override { return sectan::local_models(sol); }
    nb::tuple state() const override;
    sectan::solution<double, F> sol;
};
struct py_solution {
    std::shared_ptr<const solution_api> s;
};
template <class F>
py_solution wrap(sectan::solution<double, F>&& s) {
    return {std::make_shared<const solution_of<F>>(std::move(s))};
}

/// fn(the C++ forcing model f is), or nullopt when f is none (a number, a callable, ...).
template <class Fn>
auto with_forcing_model(nb::handle f, Fn&& fn) -> std::optional<decltype(fn(std::declval<const fc::constant<double>&>()))> {
    if (nb::isinstance<fc::constant<double>>(f)) return fn(nb::cast<const fc::constant<double>&>(f));
    if (nb::isinstance<fc::polynomial<double>>(f)) return fn(nb::cast<const fc::polynomial<double>&>(f));
    if (nb::isinstance<fc::piecewise_constant<double>>(f)) return fn(nb::cast<const fc::piecewise_constant<double>&>(f));
    if (nb::isinstance<fc::piecewise_linear<double>>(f)) return fn(nb::cast<const fc::piecewise_linear<double>&>(f));
    if (nb::isinstance<fc::sinusoid<double>>(f)) return fn(nb::cast<const fc::sinusoid<double>&>(f));
    return std::nullopt;
}

py_solution solve_py(nb::handle r, nb::handle f, double t0, double y0, double t_end, const sectan::options& o) {
    return with_resistance(r, [&](const auto& res) -> py_solution {
        auto run = [&](const auto& model) {
            nb::gil_scoped_release release;
            return wrap(sectan::solve(res, model, t0, y0, t_end, o));
        };
        if (auto sol = with_forcing_model(f, run)) return std::move(*sol);
        if (PyFloat_Check(f.ptr()) || PyLong_Check(f.ptr())) return run(fc::constant<double>{nb::cast<double>(f)});
        if (!PyCallable_Check(f.ptr()))
            throw nb::type_error("forcing must be a sectan.forcing model, a number or a callable float(float)");
        // A Python callable: resampled by solve (forcing::sampled); only its calls hold the GIL.
        nb::object fn = nb::borrow(f);
        auto call = [&fn](double t) {
            nb::gil_scoped_acquire gil;
            return nb::cast<double>(fn(t));
        };
        return run(call);
    });
}

out_array eval_array(const py_solution& s, sectan::bound b, const in_array& ts) {
    const std::size_t n = ts.size();
    auto* out = new double[n];
    out_array result = owned(out, shape_of(ts));
    {
        nb::gil_scoped_release release;
        s.s->eval_many(b, ts.data(), n, out);
    }
    return result;
}

/// A 1-D view of a vector (a Python list of times).
in_array view(const std::vector<double>& v) {
    const std::size_t shape[1] = {v.size()};
    return in_array(v.data(), 1, shape, nb::handle());
}
/// As solution::mid and width (the same expressions, so the same bits).
double mid_of(double lo, double hi) { return (lo + hi) / 2.0; }
double width_of(double lo, double hi) { return hi - lo; }
template <class Op>
out_array combine(const py_solution& s, const in_array& ts, Op op) {
    const std::size_t n = ts.size();
    auto* out = new double[n];
    out_array result = owned(out, shape_of(ts));
    {
        nb::gil_scoped_release release;
        std::vector<double> hi(n);
        s.s->eval_many(sectan::bound::lower, ts.data(), n, out);
        s.s->eval_many(sectan::bound::upper, ts.data(), n, hi.data());
        for (std::size_t i = 0; i < n; ++i) out[i] = op(out[i], hi[i]);
    }
    return result;
}

// ---- stepper and fleet over every resistance ------------------------------------------------------
template <template <class, class> class Front>
using front_of = std::variant<Front<double, power_law>, Front<double, signed_power_law>, Front<double, power_sum>>;

struct py_stepper {
    front_of<sectan::stepper> s;
    sectan::options options; // what it was built with (its state rebuilds with them)
};
py_stepper make_stepper(nb::handle r, double y0, const sectan::options& o, double t0) {
    return with_resistance(r, [&](const auto& res) {
        using R = std::decay_t<decltype(res)>;
        return py_stepper{sectan::stepper<double, R>(res, y0, o, t0), o};
    });
}
/// Stepper.checkpoint(): the C++ checkpoint (it shares the partition; in-process only).
template <class R>
using checkpoint_of = typename sectan::stepper<double, R>::checkpoint_type;
struct py_checkpoint {
    std::variant<checkpoint_of<power_law>, checkpoint_of<signed_power_law>, checkpoint_of<power_sum>> c;
};

struct py_fleet {
    front_of<sectan::fleet> f;
    Eigen::ArrayXd force; // the forcing of a step, copied from numpy (keeps its capacity)
    sectan::options options;
};
Eigen::ArrayXd to_eigen(const in_array& a) {
    return Eigen::Map<const Eigen::ArrayXd>(a.data(), static_cast<Eigen::Index>(a.size()));
}
out_array from_eigen(const Eigen::ArrayXd& a) {
    auto* out = new double[static_cast<std::size_t>(a.size())];
    Eigen::Map<Eigen::ArrayXd>(out, a.size()) = a;
    return owned(out, {static_cast<std::size_t>(a.size())});
}

// ---- pickling the stateful objects: their exact state (sectan::solution_parts, stepper_state,
// fleet_state) as numbers, the long parts as float64 numpy arrays (integers and enums stored as
// doubles, exact); nothing is solved again, so a Solution of a Python callable pickles too (its
// resampled panels are kept, not the callable).

/// An integer in [lo, hi] stored as a double (an enum: [0, its last value]).
int int_of(double v, const char* name, double lo = -2147483648.0, double hi = 2147483647.0) {
    if (!(v >= lo && v <= hi) || v != std::floor(v))
        throw nb::value_error(sectan::message("pickled state: ", name, " = ", v, " is not an integer in [", lo, ", ", hi, "]").c_str());
    return static_cast<int>(v);
}

/// One struct as one row of doubles and back (integers and enums exact as doubles).
template <class S>
struct row;
template <>
struct row<sectan::segment<double>> {
    static std::array<double, 12> to(const sectan::segment<double>& g) {
        return {g.t_start, g.t_end, g.y_start, g.y_end, g.slope, g.intercept, g.lo, g.hi, g.rounding, double(int(g.kind)), double(g.cell), g.quad};
    }
    static sectan::segment<double> from(const double* r) {
        return {r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], sectan::motion(int_of(r[9], "segment kind", 0, 1)),
                int_of(r[10], "segment cell"), r[11]};
    }
};
template <>
struct row<sectan::switch_event<double>> {
    static std::array<double, 7> to(const sectan::switch_event<double>& e) {
        return {e.t, double(int(e.which)), double(int(e.kind)), e.y, e.edge, double(e.from_cell), double(e.to_cell)};
    }
    static sectan::switch_event<double> from(const double* r) {
        return {r[0], sectan::bound(int_of(r[1], "switch bound", 0, 1)), sectan::event_kind(int_of(r[2], "switch kind", 0, 3)), r[3], r[4],
                int_of(r[5], "switch cell"), int_of(r[6], "switch cell")};
    }
};
template <>
struct row<sectan::interval<double>> {
    static std::array<double, 6> to(const sectan::interval<double>& c) {
        return {c.lo, c.hi, c.slope, c.intercept_above, c.intercept_below, double(int(c.kind))};
    }
    static sectan::interval<double> from(const double* r) {
        return {r[0], r[1], r[2], r[3], r[4], sectan::curvature(int_of(r[5], "interval curvature", 0, 3))};
    }
};
template <>
struct row<fc::sampled<double>::panel> {
    static std::array<double, 6> to(const fc::sampled<double>::panel& p) { return {p.t, p.c[0], p.c[1], p.c[2], p.c[3], p.band}; }
    static fc::sampled<double>::panel from(const double* r) { return {r[0], {r[1], r[2], r[3], r[4]}, r[5]}; }
};
template <>
struct row<sectan::bound_state<double>> {
    static std::array<double, 7> to(const sectan::bound_state<double>& b) {
        return {b.t, b.y, double(b.cell), double(b.hold_lo), double(b.hold_hi), double(b.holding), double(b.domain_hold)};
    }
    static sectan::bound_state<double> from(const double* r) {
        return {r[0], r[1], int_of(r[2], "cell"), int_of(r[3], "hold_lo"), int_of(r[4], "hold_hi"), int_of(r[5], "holding", 0, 1) == 1,
                int_of(r[6], "domain_hold", 0, 1) == 1};
    }
};
template <>
struct row<sectan::local_model<double>> {
    static std::array<double, 9> to(const sectan::local_model<double>& m) {
        return {m.lo, m.hi, m.a, m.secant, m.tangent, m.above, m.below, m.width, double(int(m.kind))};
    }
    static sectan::local_model<double> from(const double* r) {
        return {r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], sectan::curvature(int_of(r[8], "band curvature", 0, 3))};
    }
};
template <>
struct row<sectan::detail::defect_step<double>> {
    static std::array<double, 8> to(const sectan::detail::defect_step<double>& d) {
        return {d.t_start, d.t_end, d.c[0], d.c[1], d.c[2], d.c[3], d.below, d.above};
    }
    static sectan::detail::defect_step<double> from(const double* r) { return {r[0], r[1], {r[2], r[3], r[4], r[5]}, r[6], r[7]}; }
};
template <class S>
constexpr std::size_t cols_of = std::tuple_size_v<decltype(row<S>::to(std::declval<const S&>()))>;

/// The structs as a (n, cols) float64 array.
template <class S>
out_array pack(const std::vector<S>& v) {
    constexpr std::size_t cols = cols_of<S>;
    auto* out = new double[v.size() * cols];
    out_array a = owned(out, {v.size(), cols});
    for (std::size_t i = 0; i < v.size(); ++i) {
        const auto x = row<S>::to(v[i]);
        std::copy(x.begin(), x.end(), out + i * cols);
    }
    return a;
}
/// The structs of a pickled (n, cols) array (ValueError naming the field otherwise).
template <class S>
std::vector<S> unpack(nb::handle h, const char* name) {
    constexpr std::size_t cols = cols_of<S>;
    in_array a;
    if (!nb::try_cast(h, a) || a.ndim() != 2 || a.shape(1) != cols)
        throw nb::value_error(sectan::message("pickled state: ", name, " must be a float64 array of shape (n, ", cols, ")").c_str());
    std::vector<S> v;
    v.reserve(a.shape(0));
    for (std::size_t i = 0; i < a.shape(0); ++i) v.push_back(row<S>::from(a.data() + i * cols));
    return v;
}

// The forcing of a solution by name: the bound Python models pickle themselves; a resampled
// callable (forcing::sampled) is kept as its panels.
template <class F> constexpr const char* forcing_tag = nullptr;
template <> constexpr const char* forcing_tag<fc::constant<double>> = "Constant";
template <> constexpr const char* forcing_tag<fc::polynomial<double>> = "Polynomial";
template <> constexpr const char* forcing_tag<fc::piecewise_constant<double>> = "PiecewiseConstant";
template <> constexpr const char* forcing_tag<fc::piecewise_linear<double>> = "PiecewiseLinear";
template <> constexpr const char* forcing_tag<fc::sinusoid<double>> = "Sinusoid";
template <> constexpr const char* forcing_tag<fc::sampled<double>> = "sampled";

template <class F>
nb::tuple solution_of<F>::state() const {
    const auto& f = sol.forcing();
    nb::object forcing;
    if constexpr (std::is_same_v<F, fc::sampled<double>>) {
        forcing = nb::make_tuple(pack(f.panel_data()), f.t_end());
    } else {
        forcing = nb::cast(f, nb::rv_policy::copy);
    }
    return nb::make_tuple(forcing_tag<F>, forcing, sol.t0(), sol.t_end(), pack(sol.segments(sectan::bound::lower)),
                          pack(sol.segments(sectan::bound::upper)), pack(sol.switches()), pack(sol.intervals()), sol.max_width(),
                          pack(sol.corrected_steps()));
}

/// Solution.__setstate__: sectan::solution::from_parts on the pickled parts (checked there).
void set_solution_state(py_solution* s, const nb::tuple& st) {
    if (st.size() != 9 && st.size() != 10) throw nb::value_error("pickled state: a Solution's state is a tuple of 9 or 10 items");
    const std::string tag = nb::cast<std::string>(st[0]);
    auto build = [&](auto forcing) {
        using F = decltype(forcing);
        sectan::solution_parts<double, F> p{std::move(forcing), nb::cast<double>(st[2]), nb::cast<double>(st[3]),
                                            unpack<sectan::segment<double>>(st[4], "lower segments"),
                                            unpack<sectan::segment<double>>(st[5], "upper segments"),
                                            unpack<sectan::switch_event<double>>(st[6], "switches"),
                                            unpack<sectan::interval<double>>(st[7], "intervals"), nb::cast<double>(st[8])};
        if (st.size() == 10) p.corrected = unpack<sectan::detail::defect_step<double>>(st[9], "corrected steps");
        new (s) py_solution{std::make_shared<const solution_of<F>>(sectan::solution<double, F>::from_parts(std::move(p)))};
    };
    if (tag == "Constant") return build(nb::cast<fc::constant<double>>(st[1]));
    if (tag == "Polynomial") return build(nb::cast<fc::polynomial<double>>(st[1]));
    if (tag == "PiecewiseConstant") return build(nb::cast<fc::piecewise_constant<double>>(st[1]));
    if (tag == "PiecewiseLinear") return build(nb::cast<fc::piecewise_linear<double>>(st[1]));
    if (tag == "Sinusoid") return build(nb::cast<fc::sinusoid<double>>(st[1]));
    if (tag != "sampled") throw nb::value_error(("pickled state: unknown forcing '" + tag + "'").c_str());
    const nb::tuple ft = nb::cast<nb::tuple>(st[1]);
    if (ft.size() != 2) throw nb::value_error("pickled state: a resampled forcing is (panels, t_end)");
    auto ps = unpack<fc::sampled<double>::panel>(ft[0], "forcing panels");
    build(fc::sampled<double>(std::move(ps), nb::cast<double>(ft[1])));
}

// Steppers and fleets: (seat, direction, first, count, lo, hi, order) and per bound (t, y, cell,
// hold_lo, hold_hi, holding, domain_hold).
using extent_tuple = std::tuple<double, double, int, std::size_t, double, double, sectan::bracket_order>;
using bound_tuple = std::tuple<double, double, int, int, int, bool, bool>;
extent_tuple to_tuple(const sectan::partition_extent<double>& e) { return {e.seat, e.direction, e.first, e.count, e.lo, e.hi, e.order}; }
sectan::partition_extent<double> extent_of(const extent_tuple& e) {
    return {std::get<0>(e), std::get<1>(e), std::get<2>(e), std::get<3>(e), std::get<4>(e), std::get<5>(e), std::get<6>(e)};
}
bound_tuple to_tuple(const sectan::bound_state<double>& b) { return {b.t, b.y, b.cell, b.hold_lo, b.hold_hi, b.holding, b.domain_hold}; }
sectan::bound_state<double> bound_of(const bound_tuple& b) {
    return {std::get<0>(b), std::get<1>(b), std::get<2>(b), std::get<3>(b), std::get<4>(b), std::get<5>(b), std::get<6>(b)};
}
/// The resistance a stepper or fleet of this variant alternative holds, or a TypeError naming both.
template <class R>
const R& same_resistance(nb::handle r, const char* what) {
    if (!nb::isinstance<R>(r))
        throw nb::type_error(sectan::message(what, ": this object was built with a ", nb::type_name(nb::type<R>()).c_str(), ", not a ",
                                             nb::type_name(r.type()).c_str(), " (build a new one for another kind of resistance)")
                                 .c_str());
    return nb::cast<const R&>(r);
}

/// __reduce__ for every pickle protocol (nanobind's default reduction needs protocol 2): the
/// object is cls.__new__(cls), then __setstate__(__getstate__()). copy.deepcopy takes it too.
nb::object reduce(nb::handle self) {
    return nb::make_tuple(nb::module_::import_("copyreg").attr("__newobj__"), nb::make_tuple(self.type()), self.attr("__getstate__")());
}

// ---- pickling helpers -------------------------------------------------------------------------------
using options_state = std::tuple<std::optional<double>, std::vector<double>, std::optional<double>, std::optional<double>, double,
                                 std::size_t, std::size_t, int, sectan::bracket_order>;

const char* curvature_name(sectan::curvature c) {
    switch (c) {
    case sectan::curvature::convex: return "convex";
    case sectan::curvature::concave: return "concave";
    case sectan::curvature::linear: return "linear";
    default: return "mixed";
    }
}

nb::dict local_model_dict(const sectan::local_model<double>& m) {
    nb::dict d;
    d["lo"] = m.lo;
    d["hi"] = m.hi;
    d["a"] = m.a;
    d["b"] = m.secant;
    d["B"] = m.tangent;
    d["above"] = m.above;
    d["below"] = m.below;
    d["width"] = m.width;
    d["curvature"] = curvature_name(m.kind);
    return d;
}

/// A resistance d * y^l (PowerLaw, SignedPowerLaw).
template <class Power>
void bind_power(nb::module_& m, const char* name, const char* doc) {
    nb::class_<Power>(m, name, doc)
        .def(nb::init<double, double>(), "d"_a, "l"_a)
        .def_rw("d", &Power::d)
        .def_rw("l", &Power::l)
        .def("value", &Power::value, "y"_a, "R(y)")
        .def("derivative", &Power::derivative, "y"_a, "R'(y)")
        .def("__getstate__", [](const Power& r) { return std::make_pair(r.d, r.l); })
        .def("__setstate__", [](Power& r, std::pair<double, double> s) { new (&r) Power{s.first, s.second}; })
        .def("__reduce__", &reduce)
        .def("__repr__", [name = std::string(name)](const Power& r) { return name + "(" + repr_number(r.d) + ", " + repr_number(r.l) + ")"; });
}
/// A forcing given by a table (times, values): PiecewiseConstant, PiecewiseLinear.
template <class Table>
void bind_table(nb::module_& fm, const char* name, const char* doc) {
    using columns = std::tuple<std::vector<double>, std::vector<double>>;
    nb::class_<Table>(fm, name, doc)
        .def("__init__", [](Table* p, std::vector<double> t, std::vector<double> v) { new (p) Table{std::move(t), std::move(v)}; },
             "times"_a, "values"_a)
        .def_rw("times", &Table::times)
        .def_rw("values", &Table::values)
        .def("__call__", [](const Table& p, double t) { return p(t); }, "t"_a, "F(t)")
        .def("__getstate__", [](const Table& p) { return columns{p.times, p.values}; })
        .def("__setstate__", [](Table& p, const columns& s) { new (&p) Table{std::get<0>(s), std::get<1>(s)}; })
        .def("__reduce__", &reduce);
}

} // namespace

NB_MODULE(_core, m) {
    m.doc() = "sectan core: guaranteed brackets lower(t) <= y(t) <= upper(t) for y' + R(y) = F(t)";

    // ---- errors: the C++ hierarchy (sectan/error.hpp) as Python exceptions
    static nb::exception<sectan::curvature_error> curvature_exc(m, "CurvatureError", PyExc_ValueError);
    static nb::exception<sectan::invalid_argument> invalid_exc(m, "InvalidArgument", PyExc_ValueError);
    static nb::exception<sectan::forcing_error> forcing_exc(m, "ForcingError", PyExc_RuntimeError);
    static nb::exception<sectan::domain_error> domain_exc(m, "DomainError", PyExc_RuntimeError);
    static nb::exception<sectan::blow_up_error> blow_up_exc(m, "BlowUpError", PyExc_RuntimeError);
    static nb::exception<sectan::solver_error> solver_exc(m, "SolverError", PyExc_RuntimeError);
    static nb::exception<sectan::input_error> input_exc(m, "InputError", PyExc_RuntimeError);
    for (auto [exc, doc] : {std::pair{curvature_exc.ptr(), "A resistance whose curvature on an interval cannot be bracketed: mixed curvature without split points, or no tangent point (sectan::curvature_error)"},
                            std::pair{invalid_exc.ptr(), "A parameter has an invalid value; the message names it (sectan::invalid_argument)"},
                            std::pair{forcing_exc.ptr(), "The forcing returned a value that is not finite; the message names t (sectan::forcing_error)"},
                            std::pair{domain_exc.ptr(), "The solution would leave the resistance's domain (sectan::domain_error)"},
                            std::pair{blow_up_exc.ptr(), "The bounds grow without limit: finite-time blow-up (sectan::blow_up_error)"},
                            std::pair{solver_exc.ptr(), "A solver failed or a safety limit was reached (sectan::solver_error)"},
                            std::pair{input_exc.ptr(), "Malformed input data; the message names file, line and column (sectan::input_error)"}})
        nb::handle(exc).attr("__doc__") = nb::str(doc);

    // ---- options
    nb::enum_<sectan::bracket_order>(m, "BracketOrder", "Options.order: the bounds' shape on a cell")
        .value("linear", sectan::bracket_order::linear, "secant/tangent lines (strip ~ h^2 in the cell width h)")
        .value("riccati", sectan::bracket_order::riccati,
               "quadratics where tighter (strip ~ h^3) for piecewise-constant forcing and a resistance with an R''' bound; "
               "else lines")
        .value("automatic", sectan::bracket_order::automatic,
               "riccati (piecewise-constant forcing, width_tol <= 1e-4) or corrected (other forcing, width_tol <= 1e-3) where "
               "it applies, else linear")
        .value("corrected", sectan::bracket_order::corrected,
               "a defect-corrected bracket for smooth forcing (width ~ h^3 in the step), intersected with a coarse linear one");
    nb::class_<sectan::options>(m, "Options",
                                "How to partition y: width_tol (adaptive) or edges (explicit), not both; neither means "
                                "width_tol = 1e-6. Safety limits turn a blow-up or endless switching into an error.")
        .def(
            "__init__",
            [](sectan::options* o, std::optional<double> width_tol, std::vector<double> edges, std::optional<double> anchor,
               std::optional<double> horizon, double forcing_tol, std::size_t max_intervals, std::size_t max_segments,
               int max_refinements, sectan::bracket_order order) {
                new (o) sectan::options{width_tol, std::move(edges), anchor, horizon, forcing_tol, max_intervals, max_segments, max_refinements,
                                        order};
            },
            nb::kw_only(), "width_tol"_a = nb::none(), "edges"_a = std::vector<double>{}, "anchor"_a = nb::none(),
            "horizon"_a = nb::none(), "forcing_tol"_a = 0.0, "max_intervals"_a = std::size_t(1'000'000),
            "max_segments"_a = std::size_t(50'000'000), "max_refinements"_a = 10, "order"_a = sectan::bracket_order::linear)
        .def_rw("width_tol", &sectan::options::width_tol, "adaptive mode: upper - lower <= width_tol on [t0, t_end]")
        .def_rw("edges", &sectan::options::edges, "explicit mode: strictly increasing edges of the sub-intervals")
        .def_rw("anchor", &sectan::options::anchor, "where the adaptive partition starts (default: y0)")
        .def_rw("horizon", &sectan::options::horizon, "time scale of the strip measure (default: t_end - t0; 3600 s for a stepper)")
        .def_rw("forcing_tol", &sectan::options::forcing_tol, "band allowed when a callable is resampled (0: from width_tol)")
        .def_rw("max_intervals", &sectan::options::max_intervals)
        .def_rw("max_segments", &sectan::options::max_segments)
        .def_rw("max_refinements", &sectan::options::max_refinements)
        .def_rw("order", &sectan::options::order, "bracket order of solve, Stepper and Fleet")
        .def("__getstate__", [](const sectan::options& o) {
            return options_state{o.width_tol,     o.edges,         o.anchor,          o.horizon, o.forcing_tol,
                                 o.max_intervals, o.max_segments, o.max_refinements, o.order};
        })
        .def("__setstate__", [](sectan::options& o, const options_state& s) {
            new (&o) sectan::options{std::get<0>(s), std::get<1>(s), std::get<2>(s), std::get<3>(s),
                                     std::get<4>(s), std::get<5>(s), std::get<6>(s), std::get<7>(s), std::get<8>(s)};
        })
        .def("__reduce__", &reduce)
        .def("__repr__", [](const sectan::options& o) {
            std::string s = "Options(";
            if (o.width_tol) s += "width_tol=" + repr_number(*o.width_tol);
            if (!o.edges.empty()) s += std::string(o.width_tol ? ", " : "") + "edges=[" + std::to_string(o.edges.size()) + " edges]";
            return s + ")";
        });

    // ---- resistances
    bind_power<power_law>(m, "PowerLaw", "R(y) = d * y**l (l != 0, 1; for non-integer l defined for y >= 0)");
    bind_power<signed_power_law>(m, "SignedPowerLaw", "R(y) = d * |y|**l * sign(y): opposes motion astern too (l > 0, l != 1)");
    using terms_list = std::vector<std::pair<double, double>>;
    auto to_terms = [](const terms_list& t) {
        std::vector<sectan::power_term<double>> out;
        for (auto [c, p] : t) out.push_back({c, p});
        return out;
    };
    auto from_terms = [](const power_sum& r) {
        terms_list out;
        for (const auto& t : r.terms()) out.emplace_back(t.c, t.p);
        return out;
    };
    nb::class_<power_sum>(m, "PowerSum", "R(y) = sum c_i * y**p_i from [(c_i, p_i), ...]; inflection points become edges")
        .def("__init__", [to_terms](power_sum* r, const terms_list& t) { new (r) power_sum(to_terms(t)); }, "terms"_a)
        .def_prop_ro("terms", from_terms)
        .def("value", &power_sum::value, "y"_a, "R(y)")
        .def("derivative", &power_sum::derivative, "y"_a, "R'(y)")
        .def("__getstate__", [from_terms](const power_sum& r) { return std::make_tuple(from_terms(r)); })
        .def("__setstate__", [to_terms](power_sum& r, const std::tuple<terms_list>& s) { new (&r) power_sum(to_terms(std::get<0>(s))); })
        .def("__reduce__", &reduce)
        .def("__repr__", [from_terms](const power_sum& r) {
            std::string s = "PowerSum([";
            for (auto [c, p] : from_terms(r)) s += (s.back() == '[' ? "(" : ", (") + repr_number(c) + ", " + repr_number(p) + ")";
            return s + "])";
        });

    // ---- forcing models
    nb::module_ fm = m.def_submodule("forcing", "Closed-form forcing models F(t) (exact convolutions, certified brackets)");
    using constant = fc::constant<double>;
    using polynomial = fc::polynomial<double>;
    using pw_constant = fc::piecewise_constant<double>;
    using pw_linear = fc::piecewise_linear<double>;
    using sinusoid = fc::sinusoid<double>;
    nb::class_<constant>(fm, "Constant", "F(t) = value")
        .def("__init__", [](constant* c, double v) { new (c) constant{v}; }, "value"_a)
        .def_rw("value", &constant::value)
        .def("__call__", [](const constant& c, double t) { return c(t); }, "t"_a, "F(t)")
        .def("__getstate__", [](const constant& c) { return std::make_tuple(c.value); })
        .def("__setstate__", [](constant& c, std::tuple<double> s) { new (&c) constant{std::get<0>(s)}; })
        .def("__reduce__", &reduce)
        .def("__repr__", [](const constant& c) { return "Constant(" + repr_number(c.value) + ")"; });
    nb::class_<polynomial>(fm, "Polynomial", "F(t) = sum_k coeffs[k] * (t - t_ref)**k")
        .def("__init__", [](polynomial* p, std::vector<double> c, double t_ref) { new (p) polynomial{std::move(c), t_ref}; }, "coeffs"_a,
             "t_ref"_a = 0.0)
        .def_rw("coeffs", &polynomial::coeffs)
        .def_rw("t_ref", &polynomial::t_ref)
        .def("__call__", [](const polynomial& p, double t) { return p(t); }, "t"_a, "F(t)")
        .def("__getstate__", [](const polynomial& p) { return std::make_tuple(p.coeffs, p.t_ref); })
        .def("__setstate__", [](polynomial& p, std::tuple<std::vector<double>, double> s) { new (&p) polynomial{std::get<0>(s), std::get<1>(s)}; })
        .def("__reduce__", &reduce)
        .def("__repr__", [](const polynomial& p) { return "Polynomial(" + std::to_string(p.coeffs.size()) + " coefficients)"; });
    bind_table<pw_constant>(fm, "PiecewiseConstant",
                            "Engine orders: values[i] on [times[i], times[i+1]); values[0] before times[0], the last after");
    bind_table<pw_linear>(fm, "PiecewiseLinear", "Sampled thrust: linear between (times[i], values[i]); end values held outside");
    nb::class_<sinusoid>(fm, "Sinusoid", "F(t) = amplitude * sin(omega * t + phase)")
        .def("__init__", [](sinusoid* s, double a, double w, double p) { new (s) sinusoid{a, w, p}; }, "amplitude"_a, "omega"_a,
             "phase"_a = 0.0)
        .def_rw("amplitude", &sinusoid::amplitude)
        .def_rw("omega", &sinusoid::omega)
        .def_rw("phase", &sinusoid::phase)
        .def("__call__", [](const sinusoid& s, double t) { return s(t); }, "t"_a, "F(t)")
        .def("__getstate__", [](const sinusoid& s) { return std::make_tuple(s.amplitude, s.omega, s.phase); })
        .def("__setstate__", [](sinusoid& s, std::tuple<double, double, double> st) {
            new (&s) sinusoid{std::get<0>(st), std::get<1>(st), std::get<2>(st)};
        })
        .def("__reduce__", &reduce);

    // ---- solve and solution
    nb::class_<py_solution>(m, "Solution",
                            "A solved bracket: lower(t) <= y(t) <= upper(t) on [t0, t_end]. lower/upper/mid/width take a float "
                            "(returning a float) or an array of any shape (returning a numpy array of that shape).")
        .def("lower", [](const py_solution& s, double t) { return s.s->eval(sectan::bound::lower, t); }, "t"_a)
        .def("lower", [](const py_solution& s, const in_array& ts) { return eval_array(s, sectan::bound::lower, ts); }, "t"_a)
        .def("lower", [](const py_solution& s, const std::vector<double>& ts) { return eval_array(s, sectan::bound::lower, view(ts)); }, "t"_a)
        .def("upper", [](const py_solution& s, double t) { return s.s->eval(sectan::bound::upper, t); }, "t"_a)
        .def("upper", [](const py_solution& s, const in_array& ts) { return eval_array(s, sectan::bound::upper, ts); }, "t"_a)
        .def("upper", [](const py_solution& s, const std::vector<double>& ts) { return eval_array(s, sectan::bound::upper, view(ts)); }, "t"_a)
        .def("mid", [](const py_solution& s, double t) { return mid_of(s.s->eval(sectan::bound::lower, t), s.s->eval(sectan::bound::upper, t)); }, "t"_a)
        .def("mid", [](const py_solution& s, const in_array& ts) { return combine(s, ts, mid_of); }, "t"_a)
        .def("mid", [](const py_solution& s, const std::vector<double>& ts) { return combine(s, view(ts), mid_of); }, "t"_a)
        .def("width", [](const py_solution& s, double t) { return width_of(s.s->eval(sectan::bound::lower, t), s.s->eval(sectan::bound::upper, t)); }, "t"_a)
        .def("width", [](const py_solution& s, const in_array& ts) { return combine(s, ts, width_of); }, "t"_a)
        .def("width", [](const py_solution& s, const std::vector<double>& ts) { return combine(s, view(ts), width_of); }, "t"_a)
        .def("bounds", [](const py_solution& s, const in_array& ts) {
            const std::size_t n = ts.size();
            auto* out = new double[2 * n];
            std::vector<std::size_t> shape{n, 2};
            out_array result = owned(out, shape);
            {
                nb::gil_scoped_release release;
                std::vector<double> lo(n), hi(n);
                s.s->eval_many(sectan::bound::lower, ts.data(), n, lo.data());
                s.s->eval_many(sectan::bound::upper, ts.data(), n, hi.data());
                for (std::size_t i = 0; i < n; ++i) out[2 * i] = lo[i], out[2 * i + 1] = hi[i];
            }
            return result;
        }, "t"_a, "(n, 2) array of lower, upper at the times of a 1-D array")
        .def_prop_ro("t0", [](const py_solution& s) { return s.s->t0(); })
        .def_prop_ro("t_end", [](const py_solution& s) { return s.s->t_end(); })
        .def_prop_ro("max_width", [](const py_solution& s) { return s.s->max_width(); },
                     "a certified bound on max over [t0, t_end] of upper(t) - lower(t)")
        .def_prop_ro("segments", [](const py_solution& s) {
            return std::make_pair(s.s->segments(sectan::bound::lower), s.s->segments(sectan::bound::upper));
        }, "number of closed-form segments of (lower, upper)")
        .def_prop_ro("switches", [](const py_solution& s) { return s.s->switches(); }, "number of switching events of both bounds")
        .def("local_models", [](const py_solution& s) {
            nb::list out;
            for (const auto& lm : s.s->local_models()) out.append(local_model_dict(lm));
            return out;
        }, "the partition's bands in increasing y: lo, hi, a, b (secant), B (tangent), above, below, width, curvature")
        .def("takagi_sugeno", [](const py_solution& s) { return sectan::takagi_sugeno<double>(s.s->local_models()); },
             "the bands as a Takagi-Sugeno fuzzy model (sectan.TakagiSugeno)")
        .def("__getstate__", [](const py_solution& s) { return s.s->state(); },
             "(forcing name, forcing, t0, t_end, lower, upper, switches, intervals, max_width): the segments as they are, "
             "nothing solved again (a callable forcing is kept as its resampled panels)")
        .def("__setstate__", &set_solution_state, "state"_a)
        .def("__reduce__", &reduce);

    using ts_model = sectan::takagi_sugeno<double>;
    nb::class_<ts_model>(m, "TakagiSugeno",
                         "The bands' local models blended by triangular memberships (peaks at the band centres, feet at the "
                         "neighbouring centres, shoulders at the ends): G(y) = sum_k mu_k(y) (a_k y + (above_k + below_k)/2). "
                         "While G stays between each band's lines on the speeds visited, the speed of z' = F - G(z) stays in "
                         "the bracket (containment() checks that condition).")
        .def_prop_ro("bands", [](const ts_model& t) {
            nb::list out;
            for (const auto& lm : t.bands()) out.append(local_model_dict(lm));
            return out;
        })
        .def_prop_ro("centres", &ts_model::centres)
        .def("membership", &ts_model::membership, "k"_a, "y"_a, "mu_k(y)")
        .def("resistance", [](const ts_model& t, double y) { return t.resistance(y); }, "y"_a, "the blend G(y)")
        .def("resistance", [](const ts_model& t, const in_array& ys) {
            auto* out = new double[ys.size()];
            out_array result = owned(out, shape_of(ys));
            for (std::size_t i = 0; i < ys.size(); ++i) out[i] = t.resistance(ys.data()[i]);
            return result;
        }, "y"_a)
        .def("excess", &ts_model::excess, "y"_a, "how far G leaves band_of(y)'s strip at y (<= 0 inside)")
        .def("containment", &ts_model::containment, "y_lo"_a, "y_hi"_a, "samples"_a = 64,
             "the largest excess on samples points per band of [y_lo, y_hi] (<= 0: the condition holds)")
        .def("to_json", &ts_model::to_json, "the model as JSON, schema sectan.takagi_sugeno/1")
        .def("__getstate__", [](const ts_model& t) { return std::make_tuple(pack(t.bands())); },
             "(bands,): a (n, 9) array of lo, hi, a, b, B, above, below, width, curvature")
        .def("__setstate__", [](ts_model* t, const std::tuple<nb::object>& st) {
            new (t) ts_model(unpack<sectan::local_model<double>>(std::get<0>(st), "bands"));
        }, "state"_a)
        .def("__reduce__", &reduce);

    m.def("solve", &solve_py, "resistance"_a, "forcing"_a, "t0"_a, "y0"_a, "t_end"_a, "options"_a = sectan::options{},
          "Solves y' + R(y) = F(t), y(t0) = y0 on [t0, t_end] as a guaranteed bracket. forcing: a sectan.forcing model, "
          "a number, or a callable float(float) (resampled into cubic pieces with an error band; called with the GIL).");

    // ---- stepper
    nb::enum_<sectan::step_status>(m, "StepStatus", "What Stepper.try_step returns instead of raising")
        .value("ok", sectan::step_status::ok)
        .value("invalid_argument", sectan::step_status::invalid_argument, "bad dt or force (InvalidArgument)")
        .value("domain_error", sectan::step_status::domain_error, "the speed would leave the resistance's domain (DomainError)")
        .value("blow_up", sectan::step_status::blow_up, "finite-time blow-up (BlowUpError)")
        .value("failed", sectan::step_status::failed, "any other failure (e.g. max_segments reached: SolverError)");
    nb::enum_<sectan::fleet_layout>(m, "FleetLayout", "Where a Fleet keeps its step factors: a copy per ship (per_ship) or "
                                                      "one table per cell (per_cell, large fleets); automatic picks")
        .value("automatic", sectan::fleet_layout::automatic)
        .value("per_ship", sectan::fleet_layout::per_ship)
        .value("per_cell", sectan::fleet_layout::per_cell);

    nb::class_<py_stepper>(m, "Stepper",
                           "The bracket as a state a fixed-step simulator advances: step(dt, F) holds F over the step "
                           "(three multiply-adds while no edge is crossed).")
        .def("__init__",
             [](py_stepper* s, nb::handle r, double y0, const sectan::options& o, double t0) { new (s) py_stepper(make_stepper(r, y0, o, t0)); },
             "resistance"_a, "y0"_a, "options"_a = sectan::options{}, "t0"_a = 0.0)
        .def("step", [](py_stepper& s, double dt, double force) {
            std::visit([&](auto& st) { st.step(dt, force); }, s.s);
        }, "dt"_a, "force"_a, "advances by dt with the forcing held constant")
        .def("step", [](py_stepper& s, double dt, double f_start, double f_end) {
            std::visit([&](auto& st) { st.step(dt, f_start, f_end); }, s.s);
        }, "dt"_a, "f_start"_a, "f_end"_a, "advances by dt with the forcing linear from f_start to f_end")
        .def("step", [](py_stepper& s, double dt, nb::handle f) {
            std::visit([&](auto& st) {
                if (with_forcing_model(f, [&](const auto& model) { st.step(dt, model); return true; })) return;
                double force = 0.0; // an int or a numpy scalar, which the float overload took only with conversion
                if (!nb::try_cast(f, force)) throw nb::type_error("Stepper.step: forcing must be a number or a sectan.forcing model");
                st.step(dt, force);
            }, s.s);
        }, "dt"_a, "forcing"_a, "advances by dt under a sectan.forcing model in absolute time (its breaks inside the step respected)")
        .def("run", [](py_stepper& s, double dt, const in_array& forces) {
            if (forces.ndim() != 1) throw nb::value_error("run: forces must be a 1-D array");
            const std::size_t n = forces.size();
            auto* out = new double[2 * n];
            out_array result = owned(out, {n, 2});
            {
                nb::gil_scoped_release release;
                const double* f = forces.data();
                std::visit([&](auto& st) {
                    for (std::size_t i = 0; i < n; ++i) {
                        st.step(dt, f[i]);
                        out[2 * i] = st.lower();
                        out[2 * i + 1] = st.upper();
                    }
                }, s.s);
            }
            return result;
        }, "dt"_a, "forces"_a, "steps len(forces) times by dt, forces[i] held over step i: (n, 2) array of lower, upper after each step")
        .def_prop_ro("time", [](const py_stepper& s) { return std::visit([](const auto& st) { return st.time(); }, s.s); }, "t")
        .def_prop_ro("lower", [](const py_stepper& s) { return std::visit([](const auto& st) { return st.lower(); }, s.s); }, "the lower bound at time")
        .def_prop_ro("upper", [](const py_stepper& s) { return std::visit([](const auto& st) { return st.upper(); }, s.s); }, "the upper bound at time")
        .def_prop_ro("mid", [](const py_stepper& s) { return std::visit([](const auto& st) { return st.mid(); }, s.s); }, "(lower + upper) / 2")
        .def_prop_ro("width", [](const py_stepper& s) { return std::visit([](const auto& st) { return st.width(); }, s.s); }, "upper - lower")
        .def_prop_ro("intervals", [](const py_stepper& s) { return std::visit([](const auto& st) { return st.intervals(); }, s.s); },
                     "the number of sub-intervals of y created so far")
        .def("prebuild", [](py_stepper& s, double lo, double hi) { std::visit([&](auto& st) { st.prebuild(lo, hi); }, s.s); }, "y_lo"_a,
             "y_hi"_a, "creates the sub-intervals covering [y_lo, y_hi] now")
        .def("try_step", [](py_stepper& s, double dt, double force) {
            return std::visit([&](auto& st) { return st.try_step(dt, force); }, s.s);
        }, "dt"_a, "force"_a, "as step(dt, force), but bad input or a failure is returned as a StepStatus instead of raised; "
                              "invalid_argument leaves the state untouched, after another failure it is unspecified: "
                              "restore a checkpoint")
        .def_prop_ro("resistance", [](const py_stepper& s) {
            return std::visit([](const auto& st) { return nb::cast(st.resistance(), nb::rv_policy::copy); }, s.s);
        }, "a copy of the resistance the bounds follow")
        .def_prop_ro("options", [](const py_stepper& s) { return s.options; }, "a copy of the options it was built with")
        .def("set_resistance", [](py_stepper& s, nb::handle r) {
            std::visit([&](auto& st) {
                using R = std::decay_t<decltype(st.resistance())>;
                st.set_resistance(same_resistance<R>(r, "Stepper.set_resistance"));
            }, s.s);
        }, "resistance"_a, "changes the resistance (of the same kind; a sea-state change): both bounds keep their values, which still "
                           "bracket the true state, and go on with lines of the new resistance (a new partition, seated at lower)")
        .def("checkpoint", [](const py_stepper& s) {
            return std::visit([](const auto& st) { return py_checkpoint{st.checkpoint()}; }, s.s);
        }, "the full state, cheaply (it shares the partition): restore(cp) and stepping on gives exactly what stepping on from "
           "here gives. In this process only; pickle the Stepper to keep a state elsewhere")
        .def("restore", [](py_stepper& s, const py_checkpoint& cp) {
            std::visit([&](auto& st) {
                using C = typename std::decay_t<decltype(st)>::checkpoint_type;
                const C* c = std::get_if<C>(&cp.c);
                if (c == nullptr) throw nb::type_error("Stepper.restore: the checkpoint is of a Stepper with another kind of resistance");
                st.restore(*c);
            }, s.s);
        }, "checkpoint"_a, "goes back to a checkpoint (of this Stepper or another with the same kind of resistance), "
                           "its resistance included")
        .def("another", [](const py_stepper& s, double y0, double t0) {
            return std::visit([&](const auto& st) { return py_stepper{std::decay_t<decltype(st)>(st, y0, t0), s.options}; }, s.s);
        }, "y0"_a, "t0"_a = 0.0, "another ship of the same hull at (t0, y0), sharing this one's partition (its cells are built once; "
                                 "the same bits as a Stepper with options.anchor at this one's seat)")
        .def("copy", [](const py_stepper& s) { return py_stepper{s.s, s.options}; }, "an independent copy (sharing the append-only partition)")
        .def("__copy__", [](const py_stepper& s) { return py_stepper{s.s, s.options}; })
        .def("__getstate__", [](const py_stepper& s) {
            return std::visit([&](const auto& st) {
                const sectan::stepper_state<double> x = st.state();
                return nb::make_tuple(nb::cast(st.resistance(), nb::rv_policy::copy), s.options, to_tuple(x.partition),
                                      to_tuple(x.lower), to_tuple(x.upper));
            }, s.s);
        }, "(resistance, options, partition, lower, upper): sectan::stepper_state, exact; the partition is rebuilt from "
           "where it was seated and how far it had grown")
        .def("__setstate__", [](py_stepper* s, const std::tuple<nb::object, sectan::options, extent_tuple, bound_tuple, bound_tuple>& st) {
            const auto& [r, o, e, lo, hi] = st;
            const sectan::stepper_state<double> x{extent_of(e), bound_of(lo), bound_of(hi)};
            new (s) py_stepper{with_resistance(r, [&](const auto& res) {
                using R = std::decay_t<decltype(res)>;
                return front_of<sectan::stepper>(sectan::stepper<double, R>(res, o, x));
            }), o};
        }, "state"_a)
        .def("__reduce__", &reduce);
    nb::class_<py_checkpoint>(m, "StepperCheckpoint", "What Stepper.checkpoint() returns, for Stepper.restore() (in this process only)");

    // ---- fleet
    nb::class_<py_fleet>(m, "Fleet", "N ships of one hull stepped at once (numpy arrays); ship i's bounds equal a Stepper's bit for bit")
        .def("__init__",
             [](py_fleet* f, nb::handle r, const in_array& y0, const sectan::options& o, double t0, sectan::fleet_layout layout) {
                 if (y0.ndim() != 1) throw nb::value_error("Fleet: y0 must be a 1-D array");
                 const Eigen::ArrayXd y = to_eigen(y0);
                 new (f) py_fleet{with_resistance(r, [&](const auto& res) {
                     using R = std::decay_t<decltype(res)>;
                     return front_of<sectan::fleet>(std::in_place_type<sectan::fleet<double, R>>, res, y, o, t0, layout);
                 }), Eigen::ArrayXd(), o};
             },
             "resistance"_a, "y0"_a, "options"_a = sectan::options{}, "t0"_a = 0.0, "layout"_a = sectan::fleet_layout::automatic)
        .def("step", [](py_fleet& f, double dt, const in_array& force) {
            if (force.ndim() != 1) throw nb::value_error("Fleet.step: force must be a 1-D array");
            f.force = to_eigen(force);
            nb::gil_scoped_release release;
            std::visit([&](auto& fl) { fl.step(dt, f.force); }, f.f);
        }, "dt"_a, "force"_a, "advances every ship by dt, force[i] held over the step for ship i")
        .def("run", [](py_fleet& f, double dt, const in_array& forces) {
            if (forces.ndim() != 2) throw nb::value_error("Fleet.run: forces must be a (steps, ships) array");
            const std::size_t steps = forces.shape(0), n = forces.shape(1);
            auto* out = new double[2 * steps * n];
            out_array result = owned(out, {steps, 2, n});
            {
                nb::gil_scoped_release release;
                std::visit([&](auto& fl) {
                    for (std::size_t k = 0; k < steps; ++k) {
                        f.force = Eigen::Map<const Eigen::ArrayXd>(forces.data() + k * n, static_cast<Eigen::Index>(n));
                        fl.step(dt, f.force);
                        Eigen::Map<Eigen::ArrayXd>(out + 2 * k * n, static_cast<Eigen::Index>(n)) = fl.lower();
                        Eigen::Map<Eigen::ArrayXd>(out + (2 * k + 1) * n, static_cast<Eigen::Index>(n)) = fl.upper();
                    }
                }, f.f);
            }
            return result;
        }, "dt"_a, "forces"_a, "steps once per row of a (steps, ships) array: (steps, 2, ships) array of lower, upper")
        .def_prop_ro("time", [](const py_fleet& f) { return std::visit([](const auto& fl) { return fl.time(); }, f.f); }, "t (every ship's)")
        .def_prop_ro("lower", [](const py_fleet& f) { return std::visit([](const auto& fl) { return from_eigen(fl.lower()); }, f.f); }, nb::rv_policy::move, "lower bounds (a copy), one per ship")
        .def_prop_ro("upper", [](const py_fleet& f) { return std::visit([](const auto& fl) { return from_eigen(fl.upper()); }, f.f); }, nb::rv_policy::move, "upper bounds (a copy), one per ship")
        .def_prop_ro("mid", [](const py_fleet& f) { return std::visit([](const auto& fl) { return from_eigen(fl.mid()); }, f.f); }, nb::rv_policy::move, "(lower + upper) / 2, one per ship")
        .def_prop_ro("width", [](const py_fleet& f) { return std::visit([](const auto& fl) { return from_eigen(fl.width()); }, f.f); }, nb::rv_policy::move, "upper - lower, one per ship")
        .def("__len__", [](const py_fleet& f) { return std::visit([](const auto& fl) { return static_cast<std::size_t>(fl.size()); }, f.f); })
        .def_prop_ro("intervals", [](const py_fleet& f) { return std::visit([](const auto& fl) { return fl.intervals(); }, f.f); },
                     "the number of sub-intervals of y created so far")
        .def_prop_ro("layout", [](const py_fleet& f) { return std::visit([](const auto& fl) { return fl.layout(); }, f.f); },
                     "the layout chosen: FleetLayout.per_ship or per_cell")
        .def("prebuild", [](py_fleet& f, double lo, double hi) { std::visit([&](auto& fl) { fl.prebuild(lo, hi); }, f.f); }, "y_lo"_a, "y_hi"_a,
             "creates the sub-intervals covering [y_lo, y_hi] now")
        .def_prop_ro("slow_last_step", [](const py_fleet& f) { return std::visit([](const auto& fl) { return std::size_t(fl.slow_last_step()); }, f.f); },
                     "how many ship-bounds took the full crossing logic in the last step")
        .def_prop_ro("scalar_last_step", [](const py_fleet& f) { return std::visit([](const auto& fl) { return std::size_t(fl.scalar_last_step()); }, f.f); },
                     "how many ships the last step redid on the scalar path")
        .def_prop_ro("resistance", [](const py_fleet& f) {
            return std::visit([](const auto& fl) { return nb::cast(fl.resistance(), nb::rv_policy::copy); }, f.f);
        }, "a copy of the resistance")
        .def_prop_ro("options", [](const py_fleet& f) { return f.options; }, "a copy of the options it was built with")
        .def("__getstate__", [](const py_fleet& f) {
            return std::visit([&](const auto& fl) {
                const sectan::fleet_state<double> x = fl.state();
                return nb::make_tuple(nb::cast(fl.resistance(), nb::rv_policy::copy), f.options, to_tuple(x.partition), x.t, x.per_cell,
                                      pack(x.lower), pack(x.upper));
            }, f.f);
        }, "(resistance, options, partition, t, per_cell, lower, upper): sectan::fleet_state, exact; lower and upper are "
           "(ships, 7) arrays of t, y, cell, hold_lo, hold_hi, holding, domain_hold")
        .def("__setstate__", [](py_fleet* f, const nb::tuple& st) {
            if (st.size() != 7) throw nb::value_error("pickled state: a Fleet's state is a tuple of 7 items");
            const sectan::options o = nb::cast<sectan::options>(st[1]);
            const sectan::fleet_state<double> x{extent_of(nb::cast<extent_tuple>(st[2])), nb::cast<double>(st[3]),
                                                unpack<sectan::bound_state<double>>(st[5], "fleet lower"),
                                                unpack<sectan::bound_state<double>>(st[6], "fleet upper"), nb::cast<bool>(st[4])};
            new (f) py_fleet{with_resistance(st[0], [&](const auto& res) {
                using R = std::decay_t<decltype(res)>;
                return front_of<sectan::fleet>(std::in_place_type<sectan::fleet<double, R>>, res, o, x);
            }), Eigen::ArrayXd(), o};
        }, "state"_a)
        .def("__reduce__", &reduce);
}

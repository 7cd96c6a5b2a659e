// After construction and prebuild(), stepping allocates nothing: every operator new in this
// program is counted (replaced global allocation functions) while the steps run.
#include "sectan_catch.hpp"

#include <sectan/sectan.hpp> // first: the core before the stepping headers
#include <sectan/fleet.hpp>
#include <sectan/ship/engine.hpp>
#include <sectan/ship/resistance_table.hpp>
#include <sectan/stepper.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete" // malloc/free behind replaced new/delete
#endif

namespace {
std::atomic<long> allocations{0};
} // namespace

void* operator new(std::size_t n) {
    ++allocations;
    if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
    ++allocations;
    const std::size_t al = static_cast<std::size_t>(a);
    if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
// The nothrow forms too (std::stable_sort's buffer uses them): otherwise the sanitizer's own
// operator new allocates what the replaced operator delete frees (alloc-dealloc-mismatch).
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    ++allocations;
    return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
    ++allocations;
    const std::size_t al = static_cast<std::size_t>(a);
    return std::aligned_alloc(al, (n + al - 1) / al * al);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t& t) noexcept { return operator new(n, a, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {
// Thrust per mass of a tanker: from stop to full and back, so the bounds cross many edges.
double thrust(int k) { return 5.0e-3 * (0.5 + 0.5 * std::sin(0.0007 * k)); }
} // namespace

TEST_CASE("the allocation counter sees allocations", "[stepper]") {
    const long before = allocations.load();
    auto* p = new double[8];
    delete[] p;
    CHECK(allocations.load() == before + 1);
}

TEST_CASE("step(dt, F) allocates nothing after prebuild, crossings included", "[stepper]") {
    sectan::options o;
    o.width_tol = 1e-3;
    auto st = sectan::stepper(sectan::power_law{7.9e-5, 2.0}, 0.5, o);
    st.prebuild(0.0, 10.0);
    const std::size_t cells = st.intervals();
    const long before = allocations.load();
    for (int k = 0; k < 20000; ++k) st.step(0.1, thrust(k));
    CHECK(allocations.load() == before);
    CHECK(st.intervals() == cells);
    CHECK(st.upper() > 3.0); // it did travel through the prebuilt cells
}

TEST_CASE("step(dt, f_start, f_end) allocates nothing after prebuild", "[stepper]") {
    sectan::options o;
    o.width_tol = 1e-3;
    auto st = sectan::stepper(sectan::power_law{7.9e-5, 2.0}, 0.5, o);
    st.prebuild(0.0, 10.0);
    const long before = allocations.load();
    for (int k = 0; k < 2000; ++k) st.step(0.1, thrust(k), thrust(k + 1));
    CHECK(allocations.load() == before);
}

TEST_CASE("a resistance table and a lagged engine piece step without allocating", "[stepper][ship]") {
    sectan::ship::resistance_table<double> table({0.0, 2.0, 4.0, 6.0, 8.0, 10.0}, {0.0, 0.3e-3, 1.3e-3, 2.9e-3, 5.2e-3, 8.3e-3});
    sectan::options o;
    o.width_tol = 1e-3;
    auto st = sectan::stepper(table, 0.5, o);
    st.prebuild(0.0, 12.0);
    const sectan::ship::relaxing_forcing<double> piece{5.0e-3, -4.0e-3, 0.0, 1.0 / 60.0};
    const long before = allocations.load();
    for (int k = 0; k < 5000; ++k) st.step(0.1, thrust(k));
    for (int k = 0; k < 2000; ++k) st.step(0.1, piece);
    CHECK(allocations.load() == before);
}

TEST_CASE("fleet::step allocates nothing after prebuild", "[stepper]") {
    sectan::options o;
    o.width_tol = 1e-3;
    o.anchor = 1.0;
    Eigen::ArrayXd y0 = Eigen::ArrayXd::LinSpaced(256, 0.2, 8.0);
    const auto layout = GENERATE(sectan::fleet_layout::per_ship, sectan::fleet_layout::per_cell);
    sectan::fleet<double, sectan::power_law<double>> fl(sectan::power_law{7.9e-5, 2.0}, y0, o, 0.0, layout);
    fl.prebuild(0.0, 10.0);
    Eigen::ArrayXd f(256);
    const long before = allocations.load();
    long slow = 0;
    for (int k = 0; k < 2000; ++k) {
        for (Eigen::Index i = 0; i < f.size(); ++i) f(i) = thrust(k + 37 * static_cast<int>(i));
        fl.step(0.1, f);
        slow += fl.slow_last_step();
    }
    CHECK(allocations.load() == before);
    CHECK(slow > 0); // the scalar second pass ran too
}

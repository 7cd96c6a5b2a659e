// sectan::detail: the fleet's table of step factors, one slot per cell of the partition, for
// the current dt.
//
// Cell k sits in slot 1 + k - first, and slot 0 is the listed ships' (zero factors, float levels
// (-inf, +inf): pass 1 never flags them; exact levels (+inf, -inf): no cached factors). The first
// fields are laid out as fleet_field (what pass 1 reads); then the exact levels and the padded
// cell, where both bounds must start (constant_step, which is what a slot holds). Pass 1's float
// levels, rounded inward, are kept apart (levels(0): down, levels(1): up). Cells are only ever
// added, at either end, so slots stay valid until dt changes.
#pragma once

#include <sectan/engine/cell.hpp>
#include <sectan/fleet/detail/pass.hpp>

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace sectan::detail {

template <class T>
class step_table {
public:
    enum field : int {
        decay = ff_decay,
        integral = ff_integral,
        k_lower = ff_k_lower,
        k_upper = ff_k_upper,
        up = ff_count,
        down,
        y_min,
        y_max,
        count
    };

    void reserve(std::size_t cells) {
        each_column([&](auto& v) { v.reserve(cells + 1); });
    }
    /// Forgets every slot, keeping the capacity (a change of dt allocates nothing).
    void clear() {
        each_column([](auto& v) { v.clear(); });
    }
    [[nodiscard]] bool covers(int k) const noexcept {
        return !columns_[0].empty() && k >= first_ && k - first_ + 1 < static_cast<int>(columns_[0].size());
    }
    /// The slot of cell k (covers(k) must hold).
    [[nodiscard]] std::size_t slot(int k) const noexcept { return static_cast<std::size_t>(1 + k - first_); }

    /// Adds the slots of the partition's cells not yet in the table, for step length dt. Returns
    /// how many were inserted below the existing ones: the slots of those moved up by as many.
    template <class Partition>
    std::size_t extend(const Partition& part, T dt) {
        const int first = part.first_index();
        const int end = first + static_cast<int>(part.size());
        if (columns_[0].empty()) {
            first_ = first;
            each_column([](auto& v) { v.emplace_back(); });
            columns_[up][0] = -infinity<T>;
            columns_[down][0] = infinity<T>;
            levels_[0][0] = -std::numeric_limits<float>::infinity();
            levels_[1][0] = std::numeric_limits<float>::infinity();
        }
        std::size_t added = 0;
        if (first < first_) { // cells appeared below: every slot moves up (prebuild avoids it)
            added = static_cast<std::size_t>(first_ - first);
            each_column([&](auto& v) { v.insert(v.begin() + 1, added, {}); });
            for (int k = first; k < first_; ++k) fill(static_cast<std::size_t>(1 + k - first), part, k, dt);
            first_ = first;
        }
        for (int k = first_ + static_cast<int>(columns_[0].size()) - 1; k < end; ++k) {
            each_column([](auto& v) { v.emplace_back(); });
            fill(columns_[0].size() - 1, part, k, dt);
        }
        return added;
    }

    [[nodiscard]] T at(field f, std::size_t j) const noexcept { return columns_[static_cast<std::size_t>(f)][j]; }
    [[nodiscard]] const T* column(int f) const noexcept { return columns_[static_cast<std::size_t>(f)].data(); }
    [[nodiscard]] const float* levels(int side) const noexcept { return levels_[static_cast<std::size_t>(side)].data(); }
    [[nodiscard]] float level(int side, std::size_t j) const noexcept { return levels_[static_cast<std::size_t>(side)][j]; }
    /// Whether slot j holds factors a constant step may use (not slot 0, not the domain floor).
    [[nodiscard]] bool usable(std::size_t j) const noexcept { return columns_[up][j] != -infinity<T>; }
    /// Slot j as the constant_step fill() wrote into it.
    [[nodiscard]] constant_step<T> step(std::size_t j) const noexcept {
        return {at(decay, j), at(integral, j), at(k_lower, j), at(k_upper, j), at(up, j), at(down, j), at(y_min, j), at(y_max, j)};
    }

private:
    /// The factors try_constant_step computes for cell k (levels (+inf, -inf) for the cell at the
    /// bottom of the domain, which only the full logic handles: the fleet lists its ships).
    template <class Partition>
    void fill(std::size_t j, const Partition& part, int k, T dt) {
        const constant_step<T> c = constant_step_of(part.at(k), dt);
        const bool floor = !part.has_below(k);
        columns_[decay][j] = c.decay;
        columns_[integral][j] = c.integral;
        columns_[k_lower][j] = c.k_lower;
        columns_[k_upper][j] = c.k_upper;
        columns_[up][j] = floor ? -infinity<T> : c.up;
        columns_[down][j] = floor ? infinity<T> : c.dn;
        columns_[y_min][j] = c.y_min;
        columns_[y_max][j] = c.y_max;
        levels_[0][j] = level_above(columns_[down][j]);
        levels_[1][j] = level_below(columns_[up][j]);
    }
    /// Applies op to every column (the exact factors and pass 1's float levels).
    template <class Op>
    void each_column(Op op) {
        for (auto& v : columns_) op(v);
        for (auto& v : levels_) op(v);
    }

    std::array<std::vector<T>, count> columns_;
    std::array<std::vector<float>, 2> levels_;
    int first_ = 0;
};

} // namespace sectan::detail

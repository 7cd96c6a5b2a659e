// sectan::detail: the fixed stack of slabs a search bisects (the crossing search, the hold
// search). No heap: a search that would need more than Capacity pending slabs stops splitting
// and decides on the slab at hand, which both searches handle conservatively.
#pragma once

#include <array>
#include <cstddef>

namespace sectan::detail {

template <class Slab, int Capacity = 256>
class bisection_stack {
public:
    void push(const Slab& s) noexcept { slabs_[static_cast<std::size_t>(top_++)] = s; }
    [[nodiscard]] Slab pop() noexcept { return slabs_[static_cast<std::size_t>(--top_)]; }
    [[nodiscard]] bool empty() const noexcept { return top_ == 0; }
    /// Whether both halves of a slab still fit.
    [[nodiscard]] bool can_split() const noexcept { return top_ + 2 <= Capacity; }

private:
    std::array<Slab, static_cast<std::size_t>(Capacity)> slabs_;
    int top_ = 0;
};

} // namespace sectan::detail

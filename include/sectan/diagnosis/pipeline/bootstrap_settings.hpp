// sectan::diagnosis: the bootstrap's settings (pipeline/bootstrap.hpp does the work).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

namespace sectan::diagnosis {

/// What the bootstrap resamples: n indices in [0, n) from `rng`.
using bootstrap_draw = std::function<std::vector<std::size_t>(std::mt19937_64& rng, std::size_t n)>;

/// Uniform with replacement. `rng() % n` rather than std::uniform_int_distribution: the latter
/// is implementation-defined, so a seed would give other resamples with another standard
/// library; the modulo bias is n / 2^64.
[[nodiscard]] inline std::vector<std::size_t> draw_with_replacement(std::mt19937_64& rng, std::size_t n) {
    std::vector<std::size_t> idx(n);
    for (auto& i : idx) i = std::size_t(rng() % n);
    return idx;
}

struct bootstrap_settings {
    std::size_t resamples = 0; ///< 0: no bootstrap
    std::uint64_t seed = 1;
    double level = 0.9;        ///< two-sided percentile intervals
    double disagreement = 2;   ///< formal errors "not to be trusted" beyond this ratio either way
    std::size_t block = 0;     ///< moving-block length (one run), samples; 0: block_length()
    bootstrap_draw draw = draw_with_replacement; ///< tests inject a broken resampler here
};

} // namespace sectan::diagnosis

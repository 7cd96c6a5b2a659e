// sectan-diagnose: command-line helpers (lists in flags, the progress bar).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace sectan_diagnose {

/// Splits "a,b,c" (--effects, --channels); empty items are dropped.
[[nodiscard]] inline std::vector<std::string> split_list(std::string_view s) {
    std::vector<std::string> out;
    std::size_t b = 0;
    for (std::size_t i = 0; i <= s.size(); ++i)
        if (i == s.size() || s[i] == ',') {
            if (i > b) out.emplace_back(s.substr(b, i - b));
            b = i + 1;
        }
    return out;
}

/// Progress bar with ETA on stderr (only used when stderr is a terminal).
struct progress_bar {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    void operator()(std::size_t done, std::size_t total) const {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double frac = total ? double(done) / double(total) : 1.0;
        const int width = 30, filled = int(frac * width);
        const double eta = done ? el * double(total - done) / double(done) : 0.0;
        std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu fits, %.1f s, ETA %.1f s ", filled,
                     "##############################", width - filled, "", done, total, el, eta);
        std::fflush(stderr);
    }
};

} // namespace sectan_diagnose

// sectan-diagnose: command-line helpers (lists in flags, progress on a terminal and in a log).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sectan_diagnose {

/// Splits "a,b,c" (--effects, --channels); empty items and repeats are dropped (first kept).
[[nodiscard]] inline std::vector<std::string> split_list(std::string_view s) {
    std::vector<std::string> out;
    std::size_t b = 0;
    for (std::size_t i = 0; i <= s.size(); ++i)
        if (i == s.size() || s[i] == ',') {
            const std::string item(s.substr(b, i - b));
            if (!item.empty() && std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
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

/// Progress as whole lines on stderr when it is not a terminal (a log, CI): the first fit, then
/// at most one line per `every` seconds, and the last; e.g.
/// "progress: 37/120 fits, 12 s elapsed, ~20 s left".
struct progress_lines {
    double every = 5;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    std::shared_ptr<double> last = std::make_shared<double>(-1e300); // shared: std::function copies
    void operator()(std::size_t done, std::size_t total) const {
        const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (done != 1 && done != total && el - *last < every) return;
        *last = el;
        const double left = done ? el * double(total - done) / double(done) : 0.0;
        std::fprintf(stderr, "progress: %zu/%zu fits, %.0f s elapsed, ~%.0f s left\n", done, total, el, left);
        std::fflush(stderr);
    }
};

} // namespace sectan_diagnose

// libFuzzer target for the trial-data CSV reader: any input either parses or is refused with a
// sectan::input_error; anything else (another exception, a crash, a sanitizer report) is a bug.
#include <sectan/diagnosis/data/csv.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const auto d = sectan::diagnosis::parse_trial_csv(text, "fuzz.csv");
        // What the reader promises about accepted data.
        for (const auto& r : d.runs) {
            if (r.size() < sectan::diagnosis::min_run_samples) std::abort();
            for (std::size_t i = 0; i < r.size(); ++i) {
                if (!std::isfinite(r.t[i]) || !std::isfinite(r.speed[i]) || !std::isfinite(r.thrust[i])) std::abort();
                if (i > 0 && !(r.t[i] > r.t[i - 1])) std::abort();
            }
            if (d.has_heading != (r.heading.size() == r.size()) && d.has_heading) std::abort();
        }
    } catch (const sectan::input_error&) {
    }
    return 0;
}

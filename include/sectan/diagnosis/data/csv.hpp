// sectan::diagnosis: the trial-data CSV reader.
//
// Strict on purpose: a diagnosis built on a silently mangled file is worse than none, so every
// defect is an input_error naming file, line and column. Columns `run`, `t`, `thrust`, `speed`
// are required; `heading` and `wind` are optional; every other column must be numeric and is
// kept as a channel (issue 7 builds force terms from them).
#pragma once

#include <sectan/error.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace sectan::diagnosis {

/// One trial run: samples sorted by strictly increasing `t`.
struct run_data {
    std::string label;
    std::vector<double> t, thrust, speed;
    std::vector<double> heading; ///< degrees; empty when the file has no `heading` column
    std::vector<double> wind;    ///< head-wind component (m/s); empty when absent
    std::map<std::string, std::vector<double>> channels; ///< every other numeric column
    [[nodiscard]] std::size_t size() const { return t.size(); }
};

/// A trial-data file: its runs in order of first appearance.
struct trial_data {
    std::string source; ///< file name used in messages
    std::vector<run_data> runs;
    std::vector<std::string> channel_names; ///< extra numeric columns, file order
    bool has_heading = false;
    bool has_wind = false;
    [[nodiscard]] std::size_t samples() const {
        std::size_t n = 0;
        for (const auto& r : runs) n += r.size();
        return n;
    }
};

/// Minimum samples per run: fewer cannot separate an effect from the nuisance initial speed.
inline constexpr std::size_t min_run_samples = 10;

namespace detail {

[[noreturn]] inline void csv_fail(const std::string& file, std::size_t line, std::size_t column,
                                  const std::string& what) {
    throw sectan::input_error(sectan::detail::message(file, ":", line, ":", column, ": ", what));
}

inline std::string trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
    return std::string(s.substr(b, e - b));
}

/// Splits one line on commas; `starts` receives each cell's 1-based column (character offset).
inline std::vector<std::string> split_cells(std::string_view line, std::vector<std::size_t>& starts) {
    std::vector<std::string> cells;
    starts.clear();
    std::size_t begin = 0;
    for (std::size_t i = 0; i <= line.size(); ++i) {
        if (i == line.size() || line[i] == ',') {
            cells.push_back(trim(line.substr(begin, i - begin)));
            starts.push_back(begin + 1);
            begin = i + 1;
        }
    }
    return cells;
}

/// Parses a finite double filling the whole cell (no locale, no trailing junk).
inline bool parse_number(const std::string& cell, double& out) {
    if (cell.empty() || cell.size() > 64) return false;
    const char* b = cell.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(b, &end);
    if (end != b + cell.size() || errno == ERANGE || !std::isfinite(v)) return false;
    out = v;
    return true;
}

} // namespace detail

/// Parses CSV text; `source` names the file in error messages.
[[nodiscard]] inline trial_data parse_trial_csv(std::string_view text, const std::string& source) {
    using detail::csv_fail;
    trial_data data;
    data.source = source;
    std::size_t pos = 0, line_no = 0;
    if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3; // UTF-8 byte order mark
    auto next_line = [&](std::string_view& line) {
        if (pos >= text.size()) return false;
        std::size_t nl = text.find('\n', pos);
        if (nl == std::string_view::npos) nl = text.size();
        line = text.substr(pos, nl - pos);
        pos = nl + 1;
        ++line_no;
        return true;
    };
    std::string_view line;
    std::vector<std::size_t> starts;
    // Header: the first non-blank line.
    std::vector<std::string> header;
    while (next_line(line)) {
        if (!detail::trim(line).empty()) {
            header = detail::split_cells(line, starts);
            break;
        }
    }
    if (header.empty()) csv_fail(source, 1, 1, "empty file (no header row)");
    const std::size_t header_line = line_no;
    const std::vector<std::size_t> header_starts = starts;
    int c_run = -1, c_t = -1, c_thrust = -1, c_speed = -1, c_heading = -1, c_wind = -1;
    std::vector<int> channel_cols;
    for (std::size_t c = 0; c < header.size(); ++c) {
        const std::string& h = header[c];
        if (h.empty()) csv_fail(source, header_line, header_starts[c], "empty column name");
        for (std::size_t p = 0; p < c; ++p)
            if (header[p] == h)
                csv_fail(source, header_line, header_starts[c], "duplicate column '" + h + "'");
        if (h == "run") c_run = int(c);
        else if (h == "t") c_t = int(c);
        else if (h == "thrust") c_thrust = int(c);
        else if (h == "speed") c_speed = int(c);
        else if (h == "heading") c_heading = int(c);
        else if (h == "wind") c_wind = int(c);
        else {
            channel_cols.push_back(int(c));
            data.channel_names.push_back(h);
        }
    }
    for (auto [col, name] : {std::pair{c_run, "run"}, std::pair{c_t, "t"}, std::pair{c_thrust, "thrust"},
                             std::pair{c_speed, "speed"}})
        if (col < 0)
            csv_fail(source, header_line, 1, std::string("missing required column '") + name + "'");
    data.has_heading = c_heading >= 0;
    data.has_wind = c_wind >= 0;

    std::map<std::string, std::size_t> run_index;
    std::vector<std::size_t> last_line; // per run: line of its previous sample
    std::vector<double> values(header.size());
    bool any_row = false;
    while (next_line(line)) {
        if (detail::trim(line).empty()) continue;
        const auto cells = detail::split_cells(line, starts);
        if (cells.size() != header.size())
            csv_fail(source, line_no, starts.back(),
                     sectan::detail::message("expected ", header.size(), " cells, found ", cells.size()));
        for (std::size_t c = 0; c < cells.size(); ++c) {
            if (int(c) == c_run) {
                if (cells[c].empty()) csv_fail(source, line_no, starts[c], "empty run label");
                continue;
            }
            if (!detail::parse_number(cells[c], values[c]))
                csv_fail(source, line_no, starts[c],
                         "column '" + header[c] + "': '" + cells[c].substr(0, 40) +
                             "' is not a finite number");
        }
        any_row = true;
        const std::string& label = cells[std::size_t(c_run)];
        auto [it, fresh] = run_index.try_emplace(label, data.runs.size());
        if (fresh) {
            data.runs.push_back({});
            data.runs.back().label = label;
            for (int c : channel_cols) data.runs.back().channels[header[std::size_t(c)]];
            last_line.push_back(0);
        }
        run_data& r = data.runs[it->second];
        const double t = values[std::size_t(c_t)];
        if (!r.t.empty() && t <= r.t.back())
            csv_fail(source, line_no, starts[std::size_t(c_t)],
                     sectan::detail::message(t == r.t.back() ? "duplicate timestamp t = " : "t = ", t,
                                             t == r.t.back() ? "" : " is not increasing", " in run '",
                                             label, "' (previous sample on line ",
                                             last_line[it->second], ")"));
        last_line[it->second] = line_no;
        r.t.push_back(t);
        r.thrust.push_back(values[std::size_t(c_thrust)]);
        r.speed.push_back(values[std::size_t(c_speed)]);
        if (c_heading >= 0) r.heading.push_back(values[std::size_t(c_heading)]);
        if (c_wind >= 0) r.wind.push_back(values[std::size_t(c_wind)]);
        for (int c : channel_cols) r.channels[header[std::size_t(c)]].push_back(values[std::size_t(c)]);
    }
    if (!any_row) csv_fail(source, header_line + 1, 1, "no data rows after the header");
    for (std::size_t k = 0; k < data.runs.size(); ++k)
        if (data.runs[k].size() < min_run_samples)
            csv_fail(source, last_line[k], 1,
                     sectan::detail::message("run '", data.runs[k].label, "' has ", data.runs[k].size(),
                                             " samples; at least ", min_run_samples, " are needed"));
    return data;
}

/// Reads and parses a trial-data CSV file.
[[nodiscard]] inline trial_data read_trial_csv(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw sectan::input_error(path + ":0:0: cannot open file");
    std::ostringstream buf;
    buf << in.rdbuf();
    return parse_trial_csv(buf.str(), path);
}

} // namespace sectan::diagnosis

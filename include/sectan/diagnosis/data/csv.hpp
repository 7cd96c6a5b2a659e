// sectan::diagnosis: the trial-data CSV reader.
//
// Strict on purpose: a diagnosis built on a silently mangled file is worse than none, so every
// defect is an input_error naming file, line and column. Columns `run`, `t`, `thrust`, `speed`
// are required; `heading` and `wind` are optional; every other column must be numeric and is
// kept as a channel (issue 7 builds force terms from them). Cells are split by libcsv (RFC 4180:
// quoted fields with embedded ',', '"' or newlines; BOM and CRLF accepted).
#pragma once

#include <sectan/error.hpp>

#include <csv.h> // libcsv (Debian libcsv-dev): RFC 4180 parsing

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <new>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sectan::diagnosis {

/// One trial run: samples sorted by strictly increasing `t`.
struct run_data {
    std::string label;
    /// Run-local time: `t` counts from the run's first sample, which was at `t_offset` in the
    /// file (epoch timestamps, ~1.7e9 s, would leave the solvers no precision for a step).
    std::vector<double> t, thrust, speed;
    double t_offset = 0;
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
    throw sectan::input_error(sectan::message(file, ":", line, ":", column, ": ", what));
}

inline std::string trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
    return std::string(s.substr(b, e - b));
}

/// One record as libcsv delivers it (quotes removed, "" undone), with the text it came from so
/// that a message can name the line and column of a cell.
struct csv_record {
    std::vector<std::string> cells;
    std::size_t line = 0;  ///< line of the record's first character
    std::string_view text; ///< from the record's first line to the end of its last line
};

/// RFC 4180 records (quoted fields, embedded ',' '"' and newlines, CRLF) read by libcsv in
/// strict mode, one physical line at a time so records keep their line numbers; blank lines
/// outside a record are skipped. Cells are trimmed of blanks outside their quotes.
class csv_reader {
public:
    csv_reader(std::string_view text, const std::string& source) : text_(text), source_(source) {
        if (csv_init(&parser_, CSV_STRICT | CSV_STRICT_FINI | CSV_APPEND_NULL) != 0)
            throw std::bad_alloc();
    }
    ~csv_reader() { csv_free(&parser_); }
    csv_reader(const csv_reader&) = delete;
    csv_reader& operator=(const csv_reader&) = delete;

    /// The next record, or false at the end of the text.
    bool next(csv_record& out) {
        while (ready_.empty() && !finished_) feed_line();
        if (ready_.empty()) return false;
        out = std::move(ready_.front());
        ready_.erase(ready_.begin());
        return true;
    }
    [[nodiscard]] std::size_t lines() const { return line_no_; }

private:
    static void on_cell(void* s, std::size_t len, void* self) {
        auto& r = *static_cast<csv_reader*>(self);
        r.cells_.push_back(trim(std::string_view(s ? static_cast<const char*>(s) : "", s ? len : 0)));
    }
    static void on_record(int, void* self) {
        auto& r = *static_cast<csv_reader*>(self);
        r.ready_.push_back({std::move(r.cells_), r.record_line_,
                            r.text_.substr(r.record_begin_, r.pos_ - r.record_begin_)});
        r.cells_.clear();
        r.in_record_ = false;
    }
    [[noreturn]] void malformed(std::size_t at) const {
        csv_fail(source_, line_no_, at - line_begin_ + 1,
                 "malformed quoted field: a quoted field must end at its closing '\"' before the next ',' "
                 "or line end, and a '\"' inside it must be doubled (RFC 4180)");
    }
    void feed_line() {
        if (pos_ >= text_.size()) {
            pos_ = text_.size();
            if (csv_fini(&parser_, on_cell, on_record, this) != 0)
                csv_fail(source_, record_line_, 1,
                         "quoted field not closed: the file ends inside a '\"'-quoted field (RFC 4180)");
            finished_ = true;
            return;
        }
        std::size_t nl = text_.find('\n', pos_);
        nl = nl == std::string_view::npos ? text_.size() : nl + 1;
        const std::string_view line = text_.substr(pos_, nl - pos_);
        ++line_no_;
        line_begin_ = pos_;
        if (!in_record_) {
            if (trim(line).find_first_not_of('\n') == std::string::npos) { // blank line
                pos_ = nl;
                return;
            }
            in_record_ = true;
            record_line_ = line_no_;
            record_begin_ = pos_;
        }
        const std::size_t begin = pos_;
        pos_ = nl; // a record completed in this line ends here
        const std::size_t used = csv_parse(&parser_, line.data(), line.size(), on_cell, on_record, this);
        if (used != line.size()) malformed(begin + used);
    }

    std::string_view text_;
    const std::string& source_;
    csv_parser parser_{};
    std::vector<std::string> cells_;
    std::vector<csv_record> ready_;
    std::size_t pos_ = 0, line_no_ = 0, line_begin_ = 0, record_line_ = 1, record_begin_ = 0;
    bool in_record_ = false, finished_ = false;
};

/// Line and 1-based column of each cell of `r` (for messages only: the record is parsed again,
/// byte by byte, to learn where each cell starts).
inline std::vector<std::pair<std::size_t, std::size_t>> cell_positions(const csv_record& r) {
    std::vector<std::pair<std::size_t, std::size_t>> at;
    struct state {
        std::size_t offset = 0, next_start = 0;
        std::vector<std::size_t> starts;
    } st;
    csv_parser p{};
    if (csv_init(&p, CSV_STRICT | CSV_APPEND_NULL) != 0) throw std::bad_alloc();
    auto cell = [](void*, std::size_t, void* v) {
        auto& s = *static_cast<state*>(v);
        s.starts.push_back(s.next_start);
        s.next_start = s.offset + 1;
    };
    for (; st.offset < r.text.size(); ++st.offset)
        if (csv_parse(&p, r.text.data() + st.offset, 1, cell, nullptr, &st) != 1) break;
    if (st.starts.size() < r.cells.size()) csv_fini(&p, cell, nullptr, &st);
    csv_free(&p);
    for (std::size_t b : st.starts) {
        std::size_t line = r.line, line_start = 0;
        for (std::size_t i = 0; i < b && i < r.text.size(); ++i)
            if (r.text[i] == '\n') {
                ++line;
                line_start = i + 1;
            }
        at.emplace_back(line, b - line_start + 1);
    }
    while (at.size() < r.cells.size()) at.emplace_back(r.line, 1);
    return at;
}

/// x with 6 significant digits, for messages about measured values.
inline std::string fmt_g(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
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
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3); // UTF-8 byte order mark
    detail::csv_reader reader(text, source);
    detail::csv_record rec;
    // Header: the first non-blank line.
    std::vector<std::string> header;
    if (reader.next(rec)) header = rec.cells;
    if (header.empty()) csv_fail(source, 1, 1, "empty file (no header row)");
    const std::size_t header_line = rec.line;
    const auto header_at = detail::cell_positions(rec);
    if (header.size() == 1 && rec.text.find(';') != std::string_view::npos)
        csv_fail(source, header_line, 1,
                 "the header looks like ';'-separated: this reader takes ','-separated CSV (RFC 4180); "
                 "convert the file (';' to ',', and decimal commas to points)");
    int c_run = -1, c_t = -1, c_thrust = -1, c_speed = -1, c_heading = -1, c_wind = -1;
    std::vector<int> channel_cols;
    for (std::size_t c = 0; c < header.size(); ++c) {
        const std::string& h = header[c];
        if (h.empty()) csv_fail(source, header_at[c].first, header_at[c].second, "empty column name");
        for (std::size_t p = 0; p < c; ++p)
            if (header[p] == h)
                csv_fail(source, header_at[c].first, header_at[c].second, "duplicate column '" + h + "'");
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
    while (reader.next(rec)) {
        const auto& cells = rec.cells;
        const std::size_t line_no = rec.line;
        if (cells.size() == 1 && cells[0].empty()) continue; // a line of blanks
        auto at = [&](std::size_t c) { return detail::cell_positions(rec).at(c); };
        if (cells.size() != header.size()) {
            const auto [l, col] = at(cells.size() - 1);
            csv_fail(source, l, col, sectan::message("expected ", header.size(), " cells, found ", cells.size()));
        }
        for (std::size_t c = 0; c < cells.size(); ++c) {
            if (int(c) == c_run) {
                if (cells[c].empty()) csv_fail(source, at(c).first, at(c).second, "empty run label");
                continue;
            }
            if (!detail::parse_number(cells[c], values[c]))
                csv_fail(source, at(c).first, at(c).second,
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
            csv_fail(source, at(std::size_t(c_t)).first, at(std::size_t(c_t)).second,
                     sectan::message(t == r.t.back() ? "duplicate timestamp t = " : "t = ", t,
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
                     sectan::message("run '", data.runs[k].label, "' has ", data.runs[k].size(),
                                             " samples; at least ", min_run_samples, " are needed"));
    for (auto& r : data.runs) { // to run-local time (exact: t and t[0] are within a factor 2)
        r.t_offset = r.t.front();
        for (double& t : r.t) t -= r.t_offset;
    }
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

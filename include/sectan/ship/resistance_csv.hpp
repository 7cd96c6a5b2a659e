// sectan::ship: a resistance table from a CSV file of towing-tank or trial values.
//
//   auto r = sectan::ship::read_resistance_csv("kvlcc2_resistance.csv");   // speed m/s, R N
//   auto r = sectan::ship::read_resistance_csv("tank.csv", sectan::ship::knot, 1e3);  // kn, kN
//
// Two comma-separated columns per line, speed and resistance; blank lines and lines starting with
// '#' are skipped, and a first line that is not numeric is taken as a header. A malformed line
// throws sectan::input_error naming the file, line and column; a table that is not a valid
// resistance (unsorted, negative, decreasing, not starting at 0) throws sectan::invalid_argument
// naming the file and the data row (row 0 = the first data line).
#pragma once

#include <sectan/error.hpp>
#include <sectan/ship/resistance_table.hpp>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace sectan::ship {

namespace detail_csv {
/// Parses one field as a finite-or-not double; false when it is not a number at all.
inline bool parse(const std::string& field, double& out) {
    std::size_t b = field.find_first_not_of(" \t\r");
    std::size_t e = field.find_last_not_of(" \t\r");
    if (b == std::string::npos) return false;
    const std::string s = field.substr(b, e - b + 1);
    char* end = nullptr;
    errno = 0;
    out = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && !s.empty();
}
} // namespace detail_csv

/// Reads speed,resistance rows; speeds are multiplied by speed_scale (e.g. ship::knot for knots)
/// and resistances by resistance_scale (e.g. 1e3 for kN) to give m/s and N.
template <class T = double>
[[nodiscard]] resistance_table<T> read_resistance_csv(const std::string& path, T speed_scale = T(1), T resistance_scale = T(1)) {
    using sectan::message;
    std::ifstream in(path);
    if (!in) throw input_error(message(path, ": cannot open the resistance table"));
    std::vector<T> speeds, values;
    std::string line;
    int line_no = 0;
    bool seen_data = false, seen_header = false;
    while (std::getline(in, line)) {
        ++line_no;
        const std::size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        const std::size_t comma = line.find(',');
        double u = 0, r = 0;
        const bool ok_u = detail_csv::parse(line.substr(0, comma), u);
        if (!seen_data && !seen_header && !ok_u) { // a header line
            seen_header = true;
            continue;
        }
        if (comma == std::string::npos)
            throw input_error(message(path, ":", line_no, ": expected two columns 'speed,resistance', found one"));
        if (!ok_u) throw input_error(message(path, ":", line_no, ":1: the speed '", line.substr(0, comma), "' is not a number"));
        const std::string rest = line.substr(comma + 1);
        const std::size_t comma2 = rest.find(',');
        if (comma2 != std::string::npos && rest.find_first_not_of(" \t\r", comma2 + 1) != std::string::npos)
            throw input_error(message(path, ":", line_no, ":3: more than two columns"));
        if (!detail_csv::parse(rest.substr(0, comma2), r))
            throw input_error(message(path, ":", line_no, ":2: the resistance '", rest.substr(0, comma2), "' is not a number"));
        speeds.push_back(T(u) * speed_scale);
        values.push_back(T(r) * resistance_scale);
        seen_data = true;
    }
    if (!seen_data) throw input_error(message(path, ": no data rows"));
    return resistance_table<T>(std::move(speeds), std::move(values), path);
}

} // namespace sectan::ship

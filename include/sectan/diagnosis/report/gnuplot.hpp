// sectan::diagnosis: figures drawn by gnuplot (svg terminal), returned as inline SVG text.
//
// Each figure is a gnuplot script plus named data files, run in a fresh temporary folder with
// `gnuplot script.gp`; the SVG it writes is read back with its XML prolog removed, so it can be
// pasted into an HTML page. The gnuplot executable is $SECTAN_GNUPLOT, else `gnuplot` on PATH
// (Debian: gnuplot-nox). Failures are sectan::solver_error with gnuplot's own message.
#pragma once

#include <sectan/error.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>

namespace sectan::diagnosis {

struct gnuplot_figure {
    int width = 1000, height = 420;          ///< SVG size (px)
    std::string script;                      ///< gnuplot commands after the terminal/output setup
    std::map<std::string, std::string> data; ///< file name (as used in the script) -> contents
};

namespace detail {

inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

/// A fresh private folder under the system temporary directory.
inline std::filesystem::path make_temp_dir() {
    std::string templ = (std::filesystem::temp_directory_path() / "sectan-plot-XXXXXX").string();
    if (!::mkdtemp(templ.data())) throw sectan::solver_error("cannot create a temporary folder for gnuplot");
    return templ;
}

} // namespace detail

/// The gnuplot executable used for figures.
[[nodiscard]] inline std::string gnuplot_executable() {
    const char* e = std::getenv("SECTAN_GNUPLOT");
    return e && *e ? std::string(e) : std::string("gnuplot");
}

/// Runs gnuplot on `fig` and returns the <svg> element.
[[nodiscard]] inline std::string render_svg(const gnuplot_figure& fig) {
    namespace fs = std::filesystem;
    const fs::path dir = detail::make_temp_dir();
    struct cleanup {
        fs::path d;
        ~cleanup() {
            std::error_code ec;
            fs::remove_all(d, ec);
        }
    } guard{dir};
    for (const auto& [name, text] : fig.data) std::ofstream(dir / name, std::ios::binary) << text;
    {
        std::ofstream s(dir / "figure.gp");
        s << "set terminal svg size " << fig.width << "," << fig.height
          << " dynamic noenhanced font 'Helvetica,12' background rgb 'white'\n"
          << "set output 'figure.svg'\n"
          << "set encoding utf8\n"
          << fig.script << "\nunset output\n";
    }
    const std::string cmd = "cd " + detail::shell_quote(dir.string()) + " && " +
                            detail::shell_quote(gnuplot_executable()) + " figure.gp > gnuplot.log 2>&1";
    const int rc = std::system(cmd.c_str());
    std::string svg = fs::exists(dir / "figure.svg") ? detail::read_text(dir / "figure.svg") : std::string();
    const auto at = svg.find("<svg");
    if (rc != 0 || at == std::string::npos) {
        std::string log = detail::read_text(dir / "gnuplot.log");
        if (log.size() > 600) log = log.substr(0, 600) + "...";
        throw sectan::solver_error("gnuplot ('" + gnuplot_executable() + "') failed (status " + std::to_string(rc) +
                                   "); the HTML report needs gnuplot with the svg terminal (Debian: gnuplot-nox): " +
                                   log);
    }
    return svg.substr(at);
}

/// Quotes text for a gnuplot single-quoted string (the terminal is noenhanced: no markup).
[[nodiscard]] inline std::string gnuplot_text(const std::string& s) {
    std::string o = "'";
    for (char c : s) o += c == '\'' ? std::string("''") : std::string(1, c);
    return o + "'";
}

} // namespace sectan::diagnosis

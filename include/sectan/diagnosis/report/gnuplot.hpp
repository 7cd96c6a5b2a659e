// sectan::diagnosis: figures drawn by gnuplot (svg terminal), returned as inline SVG text.
//
// render_svg() is the one function of the library that starts a process: gnuplot, spawned
// directly (posix_spawnp, no shell) on a script in a fresh temporary folder. Everything else
// here only builds text.
#pragma once

#include <sectan/error.hpp>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ; // POSIX: the environment handed to gnuplot

namespace sectan::diagnosis {

struct gnuplot_figure {
    int width = 1000, height = 420;          ///< SVG size (px)
    std::string script;                      ///< gnuplot commands after the terminal/output setup
    std::map<std::string, std::string> data; ///< file name (as used in the script) -> contents
};

/// Quotes text for a gnuplot single-quoted string (the terminal is noenhanced: no markup).
[[nodiscard]] inline std::string gnuplot_text(const std::string& s) {
    std::string o = "'";
    for (char c : s) o += c == '\'' ? std::string("''") : std::string(1, c);
    return o + "'";
}

namespace detail {

inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A fresh private folder under the system temporary directory.
inline std::filesystem::path make_temp_dir() {
    std::string templ = (std::filesystem::temp_directory_path() / "sectan-plot-XXXXXX").string();
    if (!::mkdtemp(templ.data())) throw sectan::solver_error("cannot create a temporary folder for gnuplot");
    return templ;
}

/// The gnuplot executable: $SECTAN_GNUPLOT, else `gnuplot` on PATH.
[[nodiscard]] inline std::string gnuplot_executable() {
    const char* e = std::getenv("SECTAN_GNUPLOT");
    return e && *e ? std::string(e) : std::string("gnuplot");
}

/// Runs `exe script` with stdout and stderr into `log`; the exit status, or -1 when it cannot be
/// started (errno in `err`) or does not exit normally.
inline int run_gnuplot(const std::string& exe, const std::string& script, const std::string& log, int& err) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    std::string a0 = exe, a1 = script;
    char* argv[] = {a0.data(), a1.data(), nullptr};
    pid_t pid = 0;
    err = posix_spawnp(&pid, exe.c_str(), &fa, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (err != 0) return -1;
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) {
            err = errno;
            return -1;
        }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace detail

/// Draws `fig` and returns its <svg> element (XML prolog removed, ready to paste into HTML).
///
/// Runs a process: gnuplot ($SECTAN_GNUPLOT, else `gnuplot` on PATH; Debian: gnuplot-nox) on
/// the figure's script and data files, written to a fresh temporary folder that is removed
/// afterwards. Failures are sectan::solver_error with gnuplot's own message.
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
        s << "cd " << gnuplot_text(dir.string()) << "\n" // data files and output are relative to the folder
          << "set terminal svg size " << fig.width << "," << fig.height
          << " dynamic noenhanced font 'Helvetica,12' background rgb 'white'\n"
          << "set output 'figure.svg'\n"
          << "set encoding utf8\n"
          << fig.script << "\nunset output\n";
    }
    const std::string exe = detail::gnuplot_executable();
    int err = 0;
    const int rc = detail::run_gnuplot(exe, (dir / "figure.gp").string(), (dir / "gnuplot.log").string(), err);
    std::string svg = fs::exists(dir / "figure.svg") ? detail::read_text(dir / "figure.svg") : std::string();
    const auto at = svg.find("<svg");
    if (rc != 0 || at == std::string::npos) {
        std::string log = detail::read_text(dir / "gnuplot.log");
        if (log.size() > 600) log = log.substr(0, 600) + "...";
        const std::string why = err ? std::string(std::strerror(err)) : "status " + std::to_string(rc);
        throw sectan::solver_error("gnuplot ('" + exe + "') failed (" + why +
                                   "); the HTML report needs gnuplot with the svg terminal (Debian: gnuplot-nox): " +
                                   log);
    }
    return svg.substr(at);
}

} // namespace sectan::diagnosis

// sectan::diagnosis: output files that never destroy anything. Every writer of the diagnosis
// (JSON report, HTML page, trial CSV, model JSON) goes through write_files().
//
//   check_outputs({{"--out", out}, {"--html", html}}, {{"--data", data}, {"--model", model}});
//   ... the run ...
//   write_files({{out, json_text}, {html, page}}); // all replaced, or none
//
// check_outputs() runs before any work: each output's folder exists and takes a new file, an
// existing output is not read-only, no output is an input or another output (compared as
// canonical paths, and as the same inode when both exist, so ./a.csv, a.csv and a hard link are
// one file). write_files() writes each file to a temporary beside it (same folder, so the
// rename cannot cross file systems), flushes, fsyncs and closes it checking every step, and only
// when all are complete renames them into place: a full disk, a crash or Ctrl-C leaves the old
// files as they were (at worst a stray temporary). A device or pipe target (/dev/null) cannot be
// renamed over; it is written in place, last, with the same checks (--out /dev/full fails with
// "No space left on device").
#pragma once

#include <sectan/error.hpp>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sectan::diagnosis {

/// Writing an output file failed (the message names the file and the system's reason).
class output_error : public std::runtime_error, public sectan::error {
public:
    using std::runtime_error::runtime_error;
    [[nodiscard]] const char* what() const noexcept override { return std::runtime_error::what(); }
};

/// A file given on the command line: the flag that named it and its path.
struct named_path {
    std::string flag; ///< e.g. "--out"
    std::string path;
};

/// One file to write: its path and a function that writes its whole text.
struct output_file {
    std::string path;
    std::function<void(std::ostream&)> write;
    output_file(std::string p, std::function<void(std::ostream&)> w) : path(std::move(p)), write(std::move(w)) {}
    output_file(std::string p, std::string text)
        : path(std::move(p)), write([t = std::move(text)](std::ostream& o) { o << t; }) {}
};

namespace detail {

namespace fs = std::filesystem;

inline std::string errno_text(int e) { return e ? std::string(" (") + std::strerror(e) + ")" : std::string(); }

inline fs::path canonical_of(const std::string& p) {
    std::error_code ec;
    auto c = fs::weakly_canonical(fs::absolute(p, ec), ec);
    return ec ? fs::absolute(p).lexically_normal() : c;
}

inline bool same_file(const std::string& a, const std::string& b) {
    if (canonical_of(a) == canonical_of(b)) return true;
    std::error_code ec;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

/// A target that cannot be replaced by a rename (device, pipe, socket): written in place.
inline bool written_in_place(const fs::path& target) {
    std::error_code ec;
    const auto st = fs::status(target, ec);
    return !ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_directory(st);
}

/// Creates an empty temporary beside `target` (".<name>.tmp-<pid>-<n>"), with the target's
/// permissions when it exists, else 0666 minus the umask (applied by open itself); on failure
/// returns an empty path with errno set.
inline fs::path try_temp_beside(const fs::path& target) {
    static std::atomic<unsigned> serial{0};
    for (;;) {
        fs::path p = target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                                             "-" + std::to_string(serial++));
        const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno == EEXIST) continue;
        if (fd < 0) return {};
        struct stat st {};
        if (::stat(target.c_str(), &st) == 0) ::fchmod(fd, st.st_mode & 07777);
        ::close(fd);
        return p;
    }
}

inline fs::path make_temp_beside(const fs::path& target) {
    auto p = try_temp_beside(target);
    const int e = errno;
    if (p.empty())
        throw output_error(target.string() + ": cannot create a temporary file in '" + target.parent_path().string() +
                           "'" + errno_text(e));
    return p;
}

/// Writes f to `p` (truncating), flushes and closes it; throws output_error naming `shown`.
inline void write_checked(const fs::path& p, const output_file& f, const std::string& shown, bool sync) {
    errno = 0;
    std::ofstream o(p, std::ios::binary | std::ios::trunc);
    int e = errno;
    if (!o) throw output_error(shown + ": cannot open for writing" + errno_text(e));
    f.write(o);
    o.flush();
    e = errno;
    if (!o) throw output_error(shown + ": write failed" + errno_text(e));
    o.close();
    e = errno;
    if (o.fail()) throw output_error(shown + ": write failed on close" + errno_text(e));
    if (!sync) return;
    const int fd = ::open(p.c_str(), O_WRONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
        e = errno;
        if (fd >= 0) ::close(fd);
        throw output_error(shown + ": write failed on sync" + errno_text(e));
    }
    if (::close(fd) != 0) {
        e = errno;
        throw output_error(shown + ": write failed on close" + errno_text(e));
    }
}

} // namespace detail

/// Before any work: every output can be created and is neither an input nor another output.
/// Throws sectan::invalid_argument naming the flag, the path and what to do.
inline void check_outputs(const std::vector<named_path>& outputs, const std::vector<named_path>& inputs) {
    namespace fs = std::filesystem;
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const auto& o = outputs[i];
        if (o.path.empty()) continue;
        const std::string at = o.flag + " " + o.path;
        for (const auto& in : inputs)
            if (!in.path.empty() && detail::same_file(o.path, in.path))
                throw sectan::invalid_argument(at + ": is the " + in.flag + " file (" + in.path +
                                               "); name another output file, the input is never overwritten");
        for (std::size_t j = 0; j < i; ++j)
            if (!outputs[j].path.empty() && detail::same_file(o.path, outputs[j].path))
                throw sectan::invalid_argument(at + ": is also the " + outputs[j].flag +
                                               " file; give each output its own file");
        const auto target = detail::canonical_of(o.path);
        std::error_code ec;
        if (fs::is_directory(target, ec)) throw sectan::invalid_argument(at + ": is a folder; name a file in it");
        if (detail::written_in_place(target)) {
            errno = 0;
            const int fd = ::open(target.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
            const int e = errno;
            if (fd < 0 && e != ENXIO) // ENXIO: a pipe without a reader yet
                throw sectan::invalid_argument(at + ": cannot be opened for writing" + detail::errno_text(e));
            if (fd >= 0) ::close(fd);
            continue;
        }
        if (fs::exists(target, ec) && ::access(target.c_str(), W_OK) != 0)
            throw sectan::invalid_argument(at + ": exists and is read-only; make it writable or name another file");
        const auto dir = target.parent_path();
        if (!fs::is_directory(dir, ec))
            throw sectan::invalid_argument(at + ": folder '" + dir.string() +
                                           "' does not exist; create it or name another folder");
        const auto probe = detail::try_temp_beside(target); // the real test: can a file be created there?
        const int e = errno;
        if (probe.empty())
            throw sectan::invalid_argument(at + ": cannot create files in folder '" + dir.string() + "'" +
                                           detail::errno_text(e) + "; name a writable folder");
        fs::remove(probe, ec);
    }
}

/// Writes every file completely to a temporary beside it, then renames them all into place; on
/// any error the temporaries are removed, no target is touched, and output_error names the file.
inline void write_files(const std::vector<output_file>& files) {
    namespace fs = std::filesystem;
    std::vector<std::pair<fs::path, fs::path>> staged; // temporary -> target
    auto discard = [&] {
        std::error_code ec;
        for (const auto& s : staged) fs::remove(s.first, ec);
    };
    try {
        for (const auto& f : files) {
            const auto target = detail::canonical_of(f.path);
            if (detail::written_in_place(target)) continue;
            staged.emplace_back(detail::make_temp_beside(target), target);
            detail::write_checked(staged.back().first, f, f.path, true);
        }
        for (const auto& f : files) { // devices and pipes: nothing to rename, written last
            const auto target = detail::canonical_of(f.path);
            if (detail::written_in_place(target)) detail::write_checked(target, f, f.path, false);
        }
    } catch (const output_error& e) {
        discard();
        throw output_error(std::string(e.what()) + "; no output file was replaced");
    } catch (...) {
        discard();
        throw;
    }
    for (std::size_t i = 0; i < staged.size(); ++i) {
        std::error_code ec;
        fs::rename(staged[i].first, staged[i].second, ec);
        if (ec) {
            staged.erase(staged.begin(), staged.begin() + std::ptrdiff_t(i));
            discard();
            throw output_error(staged[0].second.string() + ": cannot rename the finished temporary into place (" +
                               ec.message() + ")");
        }
    }
}

/// One file: write_files({{path, text}}).
inline void write_file(const std::string& path, std::string_view text) {
    write_files({output_file(path, std::string(text))});
}

} // namespace sectan::diagnosis

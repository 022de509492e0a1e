// Text helpers shared by the text importers (engine/loaders/text_util.h).
#include "engine/loaders/text_util.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

namespace ptcr::text {

bool FileText::open(const std::string& path) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    struct stat st {};
    bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
    if (ok && st.st_size > 0) {
        void* p = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ,
                         MAP_PRIVATE | MAP_POPULATE, fd, 0);
        if (p != MAP_FAILED) {
            map_ = static_cast<char*>(p);
            size_ = static_cast<size_t>(st.st_size);
        } else {
            ok = read_all(fd);
        }
    }
    ::close(fd);
    return ok;
}

void FileText::make_writable() {
    if (!map_) return;
    copy_.assign(map_, size_);
    unmap();
}

bool FileText::read_all(int fd) {
    char chunk[1 << 16];
    for (;;) {
        ssize_t n = ::read(fd, chunk, sizeof chunk);
        if (n < 0) return false;
        if (n == 0) return true;
        copy_.append(chunk, static_cast<size_t>(n));
    }
}

void FileText::unmap() {
    if (map_) ::munmap(map_, size_);
    map_ = nullptr;
    size_ = 0;
}

bool read_whole_file(const std::string& path, std::string& out) {
    FileText f;
    if (!f.open(path)) return false;
    out.assign(f.data(), f.size());
    return true;
}

std::filesystem::path locate_file(const std::filesystem::path& dir, const std::string& written) {
    namespace fs = std::filesystem;
    fs::path p = dir / fs::path(written);
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
        fs::path alt = dir / fs::path(written).filename();
        if (fs::is_regular_file(alt, ec)) p = alt;
    }
    return p;
}

std::string trimmed(const char* b, const char* e) {
    b = skip_blanks(b, e);
    while (e > b && is_blank(e[-1])) --e;
    return std::string(b, e);
}

std::string trim_space(std::string_view s) {
    size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return std::string(s.substr(a, b - a));
}

std::vector<std::string> split(std::string_view s, char sep) {
    std::vector<std::string> out;
    size_t start = 0;
    for (size_t i = 0; i <= s.size(); ++i) {
        if (i == s.size() || s[i] == sep) {
            out.push_back(trim_space(s.substr(start, i - start)));
            start = i + 1;
        }
    }
    return out;
}

std::vector<std::string> split_words(std::string_view s) {
    std::vector<std::string> out;
    std::istringstream in{std::string(s)};
    for (std::string t; in >> t;) out.push_back(t);
    return out;
}

bool parse_double(const std::string& s, double& out) {
    if (s.empty()) return false;
    const char* b = s.data();
    const char* e = b + s.size();
    if (*b == '+') ++b;
    double v = 0.0;  // `out` stays untouched on failure
    auto [p, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || p != e || !std::isfinite(v)) return false;
    out = v;
    return true;
}

bool parse_int(const std::string& s, int& out) {
    if (s.empty()) return false;
    const char* b = s.data();
    const char* e = b + s.size();
    if (*b == '+') ++b;
    auto [p, ec] = std::from_chars(b, e, out);
    return ec == std::errc() && p == e;
}

bool parse_number_list(const std::string& s, size_t n, std::vector<double>& out) {
    std::vector<std::string> parts = split(s, ',');
    if (parts.size() != n) return false;
    out.assign(n, 0.0);
    for (size_t i = 0; i < n; ++i)
        if (!parse_double(parts[i], out[i])) return false;
    return true;
}

std::string format_g(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
    return s;
}

std::string plural(size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace ptcr::text

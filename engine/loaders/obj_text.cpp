// Text utilities of the OBJ importer (engine/loaders/obj_text.h).
#include "engine/loaders/obj_text.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <system_error>

namespace ptcr::obj {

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

std::vector<std::string> split_mtllib(const std::string& s) {
    std::vector<std::string> out;
    std::string token;
    bool escaping = false;
    for (char ch : s) {
        if (escaping) {
            escaping = false;
        } else if (ch == '\\') {
            escaping = true;
            continue;
        } else if (ch == ' ') {
            if (!token.empty()) out.push_back(token);
            token.clear();
            continue;
        }
        token += ch;
    }
    if (!token.empty()) out.push_back(token);
    return out;
}

int line_in_message(const std::string& msg) {
    size_t p = msg.find("line ");
    while (p != std::string::npos) {
        size_t q = p + 5;
        if (q < msg.size() && std::isdigit(static_cast<unsigned char>(msg[q])))
            return std::atoi(msg.c_str() + q);
        p = msg.find("line ", q);
    }
    return 0;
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

}  // namespace ptcr::obj

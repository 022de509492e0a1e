#pragma once
// Internals of the OBJ importer: the text utilities its scans and its MTL reader share (file
// bytes without a copy, lines as tinyobjloader counts them, small string helpers).
// Not part of the engine's API.
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <streambuf>
#include <string>
#include <vector>

namespace ptcr::obj {

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

/// A file's bytes: mapped read-only (no copy, which matters for 30 MB scans), or read into
/// memory when mapping fails or the text must be edited (see make_writable). As with any
/// mapped file, another process truncating it mid-load would fault; we accept that race.
class FileText {
  public:
    FileText() = default;
    FileText(const FileText&) = delete;
    FileText& operator=(const FileText&) = delete;
    ~FileText() { unmap(); }

    /// False when the file cannot be opened or read.
    bool open(const std::string& path);
    /// Copies a mapped file into memory so it can be edited in place.
    void make_writable();
    char* data() { return map_ ? map_ : copy_.data(); }
    const char* data() const { return map_ ? map_ : copy_.data(); }
    size_t size() const { return map_ ? size_ : copy_.size(); }

  private:
    bool read_all(int fd);
    void unmap();
    char* map_ = nullptr;
    size_t size_ = 0;
    std::string copy_;
};

/// Reads a whole (small) file into `out`; false when it cannot be opened or read.
bool read_whole_file(const std::string& path, std::string& out);

/// The file `written` names relative to `dir`: dir/written when that is a file, else
/// dir/(its bare file name) when that one is (models are often exported with paths of another
/// machine's tree), else dir/written.
std::filesystem::path locate_file(const std::filesystem::path& dir, const std::string& written);

/// An istream source over memory, so tinyobjloader parses without another copy. Reading never
/// writes to the get area (tinyobjloader does not put characters back), so read-only memory
/// is fine.
class MemoryBuf : public std::streambuf {
  public:
    MemoryBuf(const char* data, size_t size) {
        char* p = const_cast<char*>(data);
        setg(p, p, p + size);
    }
};

/// Calls fn(line, begin, end) for every line. Lines end at "\n", "\r\n" or a lone "\r", as in
/// tinyobjloader's safeGetline, so our line numbers agree with its messages.
template <class Fn>
void for_each_line(const char* p, const char* end, Fn&& fn) {
    int line = 0;
    if (!std::memchr(p, '\r', static_cast<size_t>(end - p))) {  // the common case: '\n' only
        while (p < end) {
            const char* nl =
                static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
            if (!nl) nl = end;
            fn(++line, p, nl);
            p = nl == end ? end : nl + 1;
        }
        return;
    }
    while (p < end) {
        ++line;
        const char* nl =
            static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
        if (!nl) nl = end;
        const char* cr =
            static_cast<const char*>(std::memchr(p, '\r', static_cast<size_t>(nl - p)));
        fn(line, p, cr ? cr : nl);
        if (cr)
            p = (cr + 1 < end && cr[1] == '\n') ? cr + 2 : cr + 1;
        else
            p = nl == end ? end : nl + 1;
    }
}

inline const char* skip_blanks(const char* p, const char* end) {
    while (p < end && is_blank(*p)) ++p;
    return p;
}

/// `rest` of a statement with surrounding blanks removed.
std::string trimmed(const char* b, const char* e);

/// tinyobjloader's SplitString for mtllib: blank-separated, backslash escapes the next char.
std::vector<std::string> split_mtllib(const std::string& s);

/// The number after "line " in a tinyobjloader message, or 0.
int line_in_message(const std::string& msg);

std::string lower(std::string s);
std::string join(const std::vector<std::string>& v, const char* sep = ", ");
std::string plural(size_t n, const char* one, const char* many);

}  // namespace ptcr::obj

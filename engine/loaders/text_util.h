#pragma once
// Text helpers shared by the text importers (OBJ + MTL in engine/loaders/obj_*.cpp, PTCR 2.0
// `.scn` in engine/loaders/scn_*.cpp): file bytes without a copy, lines, trimming, splitting,
// strict number parsing and small formatting helpers. Not part of the engine's API.
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ptcr::text {

// --- Files ---------------------------------------------------------------------------------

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

// --- Lines ---------------------------------------------------------------------------------

/// Calls fn(line, begin, end) for every line, numbered from 1. Lines end at "\n", "\r\n" or a
/// lone "\r" (as tinyobjloader's safeGetline counts them, so OBJ line numbers agree with its
/// messages).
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

// --- Trimming and splitting ----------------------------------------------------------------

/// A blank: space or tab (not a line end).
inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

inline const char* skip_blanks(const char* p, const char* end) {
    while (p < end && is_blank(*p)) ++p;
    return p;
}

/// [b, e) with surrounding blanks (spaces, tabs) removed.
std::string trimmed(const char* b, const char* e);

/// `s` with surrounding whitespace removed: every character std::isspace accepts, so a CRLF
/// file's '\r' goes too.
std::string trim_space(std::string_view s);

/// The pieces of `s` between `sep` characters, each trim_space'd; n separators give n + 1
/// pieces (empty ones kept), so "" gives one empty piece.
std::vector<std::string> split(std::string_view s, char sep);

/// The whitespace-separated words of `s` (none empty).
std::vector<std::string> split_words(std::string_view s);

// --- Numbers -------------------------------------------------------------------------------

/// A finite number making up the whole of `s` (an optional leading '+', then what
/// std::from_chars reads: no surrounding blanks, no hex prefix). On failure `out` is unchanged.
bool parse_double(const std::string& s, double& out);

/// An int making up the whole of `s` (an optional leading '+'). On failure `out` is unchanged,
/// except when `s` starts with an integer followed by other text: then, as std::from_chars
/// leaves it, `out` holds that leading integer.
bool parse_int(const std::string& s, int& out);

/// Exactly `n` comma-separated numbers (parse_double on each trimmed piece) into `out`.
/// False when the count differs (`out` is then unchanged) or a piece is not a number (`out`
/// then has n entries: the numbers before that piece, zeros from it on).
bool parse_number_list(const std::string& s, size_t n, std::vector<double>& out);

/// `v` as an ostream writes it by default (printf's %g: 6 significant digits), for messages.
std::string format_g(double v);

// --- Words ---------------------------------------------------------------------------------

/// `s` in ASCII lower case.
std::string lower(std::string s);
/// The strings of `v` with `sep` between them.
std::string join(const std::vector<std::string>& v, const char* sep = ", ");
/// "1 face", "3 faces".
std::string plural(size_t n, const char* one, const char* many);

}  // namespace ptcr::text

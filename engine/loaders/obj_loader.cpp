// Wavefront OBJ + MTL import into a SceneDesc, through tinyobjloader 2.0rc10.
//
// Debian ships tinyobjloader as a compiled library (libtinyobjloader.so exports tinyobj::LoadObj
// and tinyobj::LoadMtl), so this file only includes the header: defining
// TINYOBJLOADER_IMPLEMENTATION here would duplicate the library.
//
// tinyobjloader parses, triangulates (quads by the shorter diagonal, n-gons by ear clipping),
// resolves negative indices and records smoothing groups and per-face materials. This file adds
// what it does not do:
// - a cheap pre-scan of the text: it finds coordinates that tinyobjloader silently reads as 0
//   (NaN, Inf, non-numeric text), the line of every `v` statement, and the mtllib statements;
// - tinyobjloader aborts the whole file on one face with a zero or non-numeric index. Then the
//   offending f/l/p statements are commented out in memory (line numbers unchanged) and the
//   file is parsed once more;
// - MTL files are read by our own MaterialReader, so each material knows its file (texture
//   paths are relative to it) and which statements it really had: tinyobjloader fills defaults
//   (Kd 0.6 with map_Kd, Ni 1, Ns 1) that cannot be told from given values;
// - index and value checks, vertex de-duplication, normal generation, material mapping.
#include "engine/loaders/obj_loader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tiny_obj_loader.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <istream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <streambuf>
#include <system_error>
#include <utility>

namespace ptcr {
namespace {

namespace fs = std::filesystem;

// ------------------------------------------------------------------------------------------
// Text utilities

bool is_blank(char c) { return c == ' ' || c == '\t'; }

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
    bool open(const std::string& path) {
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
    /// Copies a mapped file into memory so it can be edited in place.
    void make_writable() {
        if (!map_) return;
        copy_.assign(map_, size_);
        unmap();
    }
    char* data() { return map_ ? map_ : copy_.data(); }
    const char* data() const { return map_ ? map_ : copy_.data(); }
    size_t size() const { return map_ ? size_ : copy_.size(); }

  private:
    bool read_all(int fd) {
        char chunk[1 << 16];
        for (;;) {
            ssize_t n = ::read(fd, chunk, sizeof chunk);
            if (n < 0) return false;
            if (n == 0) return true;
            copy_.append(chunk, static_cast<size_t>(n));
        }
    }
    void unmap() {
        if (map_) ::munmap(map_, size_);
        map_ = nullptr;
        size_ = 0;
    }
    char* map_ = nullptr;
    size_t size_ = 0;
    std::string copy_;
};

/// Reads a whole (small) file into `out`; false when it cannot be opened or read.
bool read_whole_file(const std::string& path, std::string& out) {
    FileText f;
    if (!f.open(path)) return false;
    out.assign(f.data(), f.size());
    return true;
}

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

const char* skip_blanks(const char* p, const char* end) {
    while (p < end && is_blank(*p)) ++p;
    return p;
}

/// `rest` of a statement with surrounding blanks removed.
std::string trimmed(const char* b, const char* e) {
    b = skip_blanks(b, e);
    while (e > b && is_blank(e[-1])) --e;
    return std::string(b, e);
}

/// tinyobjloader's SplitString for mtllib: blank-separated, backslash escapes the next char.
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

/// The number after "line " in a tinyobjloader message, or 0.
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

std::string join(const std::vector<std::string>& v, const char* sep = ", ") {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
    return s;
}

std::string plural(size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

// ------------------------------------------------------------------------------------------
// Pre-scan of the OBJ text

struct MtllibStatement {
    int line = 0;
    std::vector<std::string> names;
};

struct BadAttr {
    uint32_t ordinal;  ///< 0-based index among statements of its kind
    int line;
};

struct ObjScan {
    std::vector<int> v_lines;                    ///< line of each `v` statement
    std::vector<BadAttr> bad_v, bad_vn, bad_vt;  ///< non-numeric text (nan, inf, garbage)
    size_t short_v = 0;  ///< `v` with fewer than 3 coordinates (tinyobjloader uses 0)
    int first_short_v_line = 0;
    size_t faces = 0, statements = 0;
    std::vector<MtllibStatement> mtllibs;
};

bool numeric_char(char c) {
    return (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
}

/// Checks the coordinates of a v/vn/vt statement: false when a token holds anything but a
/// number's characters (tinyobjloader would read it as 0). `tokens` counts the numbers.
bool coords_numeric(const char* p, const char* end, int& tokens) {
    tokens = 0;
    bool in_token = false;
    for (; p < end; ++p) {
        char c = *p;
        if (c == '#') break;  // trailing comment
        if (is_blank(c)) {
            in_token = false;
            continue;
        }
        if (!numeric_char(c)) return false;
        if (!in_token) ++tokens;
        in_token = true;
    }
    return true;
}

ObjScan scan_obj(const char* text, size_t size) {
    ObjScan s;
    s.v_lines.reserve(size / 64);
    uint32_t nv = 0, nvn = 0, nvt = 0;
    for_each_line(text, text + size, [&](int line, const char* b, const char* e) {
        b = skip_blanks(b, e);
        if (b == e || *b == '#') return;
        ++s.statements;
        const size_t len = static_cast<size_t>(e - b);
        if (b[0] == 'v' && len > 1) {
            int tokens = 0;
            if (is_blank(b[1])) {
                s.v_lines.push_back(line);
                if (!coords_numeric(b + 2, e, tokens))
                    s.bad_v.push_back({nv, line});
                else if (tokens < 3 && s.short_v++ == 0)
                    s.first_short_v_line = line;
                ++nv;
            } else if (b[1] == 'n' && len > 2 && is_blank(b[2])) {
                if (!coords_numeric(b + 3, e, tokens)) s.bad_vn.push_back({nvn, line});
                ++nvn;
            } else if (b[1] == 't' && len > 2 && is_blank(b[2])) {
                if (!coords_numeric(b + 3, e, tokens)) s.bad_vt.push_back({nvt, line});
                ++nvt;
            }
        } else if (b[0] == 'f' && len > 1 && is_blank(b[1])) {
            ++s.faces;
        } else if (len > 6 && std::strncmp(b, "mtllib", 6) == 0 && is_blank(b[6])) {
            // tinyobjloader splits the rest of the line itself; we mirror it to load all names.
            s.mtllibs.push_back({line, split_mtllib(std::string(b + 7, e))});
        }
    });
    return s;
}

/// Parses an index as atoi would inside tinyobjloader (sign, digits); 0 when there is none.
long parse_index(const char*& p, const char* end) {
    const char* q = p;
    bool neg = false;
    if (q < end && (*q == '-' || *q == '+')) neg = *q++ == '-';
    long v = 0;
    bool any = false;
    while (q < end && *q >= '0' && *q <= '9') {
        if (v < 1000000000L) v = v * 10 + (*q - '0');
        ++q;
        any = true;
    }
    p = q;
    return any ? (neg ? -v : v) : 0;
}

/// Skips to the next '/', blank or the end, like tinyobjloader's strcspn("/ \t\r").
const char* skip_index_rest(const char* p, const char* end) {
    while (p < end && *p != '/' && !is_blank(*p)) ++p;
    return p;
}

/// True when tinyobjloader's parseTriple accepts every vertex of this f/l/p statement body.
bool element_indices_valid(const char* p, const char* end) {
    p = skip_blanks(p, end);
    while (p < end) {
        if (parse_index(p, end) == 0) return false;
        p = skip_index_rest(p, end);
        if (p < end && *p == '/') {
            ++p;
            if (p < end && *p == '/') {  // i//k
                ++p;
                if (parse_index(p, end) == 0) return false;
                p = skip_index_rest(p, end);
            } else {  // i/j or i/j/k
                if (parse_index(p, end) == 0) return false;
                p = skip_index_rest(p, end);
                if (p < end && *p == '/') {
                    ++p;
                    if (parse_index(p, end) == 0) return false;
                    p = skip_index_rest(p, end);
                }
            }
        }
        p = skip_blanks(p, end);
    }
    return true;
}

/// What comment_out_bad_elements changed.
struct Sanitized {
    size_t blanked = 0;    ///< trailing comments removed from f/l/p statements
    size_t commented = 0;  ///< statements commented out
    int first_line = 0;    ///< of the first statement commented out
};

/// Makes the text acceptable to tinyobjloader after it rejected an element line: trailing
/// comments on f/l/p statements are blanked (it reads "#" as a zero index), and statements with
/// a zero or non-numeric index are commented out. Edits in place keep every line number.
Sanitized comment_out_bad_elements(char* base, size_t size) {
    Sanitized r;
    for_each_line(base, base + size, [&](int line, const char* cb, const char* ce) {
        char* b = base + (cb - base);
        char* e = base + (ce - base);
        b = const_cast<char*>(skip_blanks(b, e));
        if (e - b < 2 || !is_blank(b[1]) || (b[0] != 'f' && b[0] != 'l' && b[0] != 'p')) return;
        if (char* hash = static_cast<char*>(std::memchr(b, '#', static_cast<size_t>(e - b)))) {
            std::fill(hash, e, ' ');
            ++r.blanked;
        }
        if (!element_indices_valid(b + 2, e)) {
            *b = '#';
            if (r.commented++ == 0) r.first_line = line;
        }
    });
    return r;
}

/// The first f statement with an index outside the data read so far (diagnostics only: run
/// when the mesh build found such faces).
int first_out_of_range_face_line(const char* text, size_t size) {
    long nv = 0, nvn = 0, nvt = 0;
    int found = 0;
    auto in_range = [](long idx, long n) { return idx > 0 ? idx <= n : (idx < 0 && -idx <= n); };
    for_each_line(text, text + size, [&](int line, const char* b, const char* e) {
        if (found) return;
        b = skip_blanks(b, e);
        if (e - b < 2) return;
        if (b[0] == 'v' && is_blank(b[1]))
            ++nv;
        else if (b[0] == 'v' && b[1] == 'n' && e - b > 2 && is_blank(b[2]))
            ++nvn;
        else if (b[0] == 'v' && b[1] == 't' && e - b > 2 && is_blank(b[2]))
            ++nvt;
        else if (b[0] == 'f' && is_blank(b[1])) {
            const char* p = skip_blanks(b + 2, e);
            while (p < e && *p != '#') {
                long idx[3] = {parse_index(p, e), 0, 0};
                p = skip_index_rest(p, e);
                for (int k = 1; k < 3 && p < e && *p == '/'; ++k) {
                    ++p;
                    idx[k] = parse_index(p, e);
                    p = skip_index_rest(p, e);
                }
                bool bad = !in_range(idx[0], nv) || (idx[1] != 0 && !in_range(idx[1], nvt)) ||
                           (idx[2] != 0 && !in_range(idx[2], nvn));
                if (bad) {
                    found = line;
                    return;
                }
                p = skip_blanks(p, e);
            }
        }
    });
    return found;
}

// ------------------------------------------------------------------------------------------
// MTL files: our reader, and a scan of which statements each material really has

struct MtlStatement {
    int line = 0;
    std::string rest;  ///< the text after the keyword, trimmed
};

/// What the MTL text said for one material (tinyobjloader's material_t has only values).
struct MtlInfo {
    std::string file;  ///< the MTL path
    std::string name;
    int line = 0;                                    ///< line of `newmtl`
    std::map<std::string, MtlStatement> statements;  ///< the last statement of each keyword

    const MtlStatement* find(const char* key) const {
        auto it = statements.find(key);
        return it == statements.end() ? nullptr : &it->second;
    }
    bool has(const char* key) const { return find(key) != nullptr; }
    int line_of(const char* key) const {
        const MtlStatement* s = find(key);
        return s ? s->line : line;
    }
};

/// Splits an MTL text into materials exactly as tinyobjloader's LoadMtl does: a material is
/// stored when the next `newmtl` starts and it has a name, and the last one always.
std::vector<MtlInfo> scan_mtl(const std::string& text, const std::string& file) {
    std::vector<MtlInfo> blocks(1);
    blocks[0].file = file;
    for_each_line(text.data(), text.data() + text.size(),
                  [&](int line, const char* b, const char* e) {
                      while (e > b && is_blank(e[-1])) --e;
                      b = skip_blanks(b, e);
                      if (b == e || *b == '#') return;
                      const char* k = b;
                      while (k < e && !is_blank(*k)) ++k;
                      std::string key(b, k);
                      if (key == "newmtl" && k < e) {
                          MtlInfo m;
                          m.file = file;
                          m.name = std::string(k + 1, e);  // tinyobjloader skips exactly one blank
                          m.line = line;
                          blocks.push_back(std::move(m));
                          return;
                      }
                      blocks.back().statements[key] = {line, trimmed(k, e)};
                  });
    std::vector<MtlInfo> stored;
    for (size_t i = 0; i + 1 < blocks.size(); ++i)
        if (!blocks[i].name.empty()) stored.push_back(std::move(blocks[i]));
    stored.push_back(std::move(blocks.back()));
    return stored;
}

/// Loads MTL files for tinyobjloader, relative to the OBJ file, recording where each material
/// came from. All names of one mtllib statement are loaded (tinyobjloader stops at the first
/// that loads), each file once.
class MtlReader : public tinyobj::MaterialReader {
  public:
    MtlReader(std::string obj_path, const std::vector<MtllibStatement>& mtllibs)
        : obj_path_(std::move(obj_path)), mtllibs_(mtllibs) {
        obj_dir_ = fs::path(obj_path_).parent_path();
    }

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* map, std::string* warn, std::string* err) override {
        (void)warn;
        (void)err;
        if (name.empty()) return false;
        std::vector<std::string> todo{name};
        int line = 0;
        for (size_t i = next_statement_; i < mtllibs_.size(); ++i) {
            const auto& names = mtllibs_[i].names;
            auto it = std::find(names.begin(), names.end(), name);
            if (it == names.end()) continue;
            todo.assign(it, names.end());
            line = mtllibs_[i].line;
            next_statement_ = i + 1;
            break;
        }
        bool any = false;
        for (const std::string& n : todo) any = load(n, line, materials, map) || any;
        return any;
    }

    std::vector<MtlInfo> info;  ///< parallel to the materials vector
    Diagnostics diag;

  private:
    bool load(const std::string& name, int line, std::vector<tinyobj::material_t>* materials,
              std::map<std::string, int>* map) {
        fs::path p = obj_dir_ / fs::path(name);
        std::error_code ec;
        if (!fs::is_regular_file(p, ec)) {
            fs::path alt = obj_dir_ / fs::path(name).filename();  // exported with another tree
            if (fs::is_regular_file(alt, ec)) p = alt;
        }
        const std::string key = p.lexically_normal().string();
        if (attempted_.count(key)) return loaded_.count(key) > 0;
        attempted_.insert(key);
        std::string text;
        if (!fs::is_regular_file(p, ec) || !read_whole_file(p.string(), text)) {
            const bool exists = fs::exists(p, ec);
            diag.warning({obj_path_, line},
                         "material library '" + name + "' " +
                             (exists ? "could not be read (" : "not found (looked for ") +
                             p.string() +
                             "); its materials fall back to the default grey diffuse material");
            return false;
        }
        loaded_.insert(key);
        const size_t before = materials->size();
        std::vector<MtlInfo> blocks = scan_mtl(text, p.string());
        MemoryBuf buf(text.data(), text.size());
        std::istream in(&buf);
        std::string w, e;
        tinyobj::LoadMtl(map, materials, &in, &w, &e);
        const size_t added = materials->size() - before;
        if (blocks.size() != added) {
            // Not expected (scan_mtl mirrors LoadMtl); keep going without statement details.
            blocks.assign(added, MtlInfo{});
            for (size_t i = 0; i < added; ++i) {
                blocks[i].file = p.string();
                blocks[i].name = (*materials)[before + i].name;
            }
        }
        for (MtlInfo& b : blocks) info.push_back(std::move(b));
        std::istringstream lines(w + "\n" + e);
        for (std::string msg; std::getline(lines, msg);) {
            if (msg.empty()) continue;
            int at = line_in_message(msg);
            size_t paren = msg.find(" (line");
            if (paren != std::string::npos) msg.erase(paren);
            diag.warning({p.string(), at}, msg);
        }
        return true;
    }

    std::string obj_path_;
    fs::path obj_dir_;
    const std::vector<MtllibStatement>& mtllibs_;
    size_t next_statement_ = 0;
    std::set<std::string> attempted_, loaded_;
};

// ------------------------------------------------------------------------------------------
// Meshes

float clamp01(float x) { return std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f; }

/// Which attribute values are usable (finite, numeric text, non-zero normals).
struct AttribValidity {
    std::vector<uint8_t> position, normal, texcoord;
    size_t bad_positions = 0, bad_normals = 0, bad_texcoords = 0;
};

AttribValidity check_attributes(const tinyobj::attrib_t& a, const ObjScan& scan) {
    AttribValidity v;
    const size_t nv = a.vertices.size() / 3, nn = a.normals.size() / 3, nt = a.texcoords.size() / 2;
    v.position.assign(nv, 1);
    v.normal.assign(nn, 1);
    v.texcoord.assign(nt, 1);
    for (size_t i = 0; i < nv; ++i) {
        const float* p = &a.vertices[3 * i];
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) v.position[i] = 0;
    }
    for (size_t i = 0; i < nn; ++i) {
        const float* n = &a.normals[3 * i];
        const glm::dvec3 d(n[0], n[1], n[2]);
        const double l2 = glm::dot(d, d);
        const bool ok = std::isfinite(l2) && l2 > 0.0;
        if (!ok) v.normal[i] = 0;
    }
    for (size_t i = 0; i < nt; ++i)
        if (!(std::isfinite(a.texcoords[2 * i]) && std::isfinite(a.texcoords[2 * i + 1])))
            v.texcoord[i] = 0;
    for (const BadAttr& b : scan.bad_v)
        if (b.ordinal < nv) v.position[b.ordinal] = 0;
    for (const BadAttr& b : scan.bad_vn)
        if (b.ordinal < nn) v.normal[b.ordinal] = 0;
    for (const BadAttr& b : scan.bad_vt)
        if (b.ordinal < nt) v.texcoord[b.ordinal] = 0;
    for (uint8_t ok : v.position) v.bad_positions += !ok;
    for (uint8_t ok : v.normal) v.bad_normals += !ok;
    for (uint8_t ok : v.texcoord) v.bad_texcoords += !ok;
    return v;
}

/// Problems met while building meshes, summed over the file.
struct BuildStats {
    size_t bad_index_faces = 0;     ///< position index out of range: face skipped
    size_t bad_position_faces = 0;  ///< a vertex with NaN/Inf/non-numeric coordinates: skipped
    size_t bad_normal_refs = 0;     ///< normal index out of range or unusable: generated
    size_t bad_texcoord_refs = 0;   ///< texcoord index out of range or unusable: (0, 0)
};

/// Scratch shared by all meshes of a file: heads of per-position chains (vertices that use a
/// position; smoothing slots at a position), indexed by OBJ position and reset after each mesh
/// by visiting only the entries used, so a file with many small meshes stays linear.
struct MeshScratch {
    std::vector<int32_t> vertex_head, slot_head;
};

/// Longest chain walked when de-duplicating: a position used with more distinct
/// (texcoord, normal) pairs than this just gets duplicate vertices (harmless), which bounds the
/// work for pathological files.
constexpr int kMaxChain = 64;

/// Builds the mesh of the triangles `faces` of `m` (null: all of them; tinyobjloader's output
/// is already triangulated, see ensure_triangles).
///
/// Vertices are de-duplicated per (position, normal, texcoord) index triple. Missing normals
/// are generated, area-weighted (the sum of the unnormalised face cross products), from the
/// faces that share the OBJ position, respecting smoothing groups as tinyobjloader exposes them
/// (per-face ids, 0 = `s off` or no `s` statement): when every face of the mesh is 0 the whole
/// mesh is smoothed (files without `s` statements, such as scans, expect smooth shading);
/// otherwise faces of group g > 0 are smoothed with the faces of group g, and faces of group 0
/// are flat. Faces sharing a position but not its index (such as the Cornell box's walls) are
/// never smoothed together.
///
/// Memory is kept lean on purpose: on the project's VM, first-touch page faults cost more than
/// the arithmetic for an 871k-triangle mesh.
MeshDesc build_mesh(const tinyobj::attrib_t& a, const tinyobj::mesh_t& m,
                    const std::vector<uint32_t>* faces, const AttribValidity& ok,
                    MeshScratch& scratch, BuildStats& stats) {
    const int64_t nv = static_cast<int64_t>(a.vertices.size() / 3);
    const int64_t nn = static_cast<int64_t>(a.normals.size() / 3);
    const int64_t nt = static_cast<int64_t>(a.texcoords.size() / 2);
    const bool has_colors = a.colors.size() == a.vertices.size() && nv > 0;
    const bool has_groups = m.smoothing_group_ids.size() == m.num_face_vertices.size();
    const size_t nfaces = faces ? faces->size() : m.num_face_vertices.size();
    auto face_at = [&](size_t i) -> size_t { return faces ? (*faces)[i] : i; };
    bool smooth_all = true;
    if (has_groups)
        for (size_t i = 0; i < nfaces && smooth_all; ++i)
            smooth_all = m.smoothing_group_ids[face_at(i)] == 0;

    if (scratch.vertex_head.size() < static_cast<size_t>(nv)) {
        scratch.vertex_head.assign(static_cast<size_t>(nv), -1);
        scratch.slot_head.assign(static_cast<size_t>(nv), -1);
    }

    MeshDesc out;
    // Closed triangle meshes have about half as many vertices as triangles.
    const size_t guess = nfaces / 2 + 16;
    out.positions.reserve(guess);
    out.normals.reserve(guess);
    out.indices.reserve(nfaces * 3);
    std::vector<uint32_t> v_pos;  // OBJ position of each vertex
    std::vector<int32_t> v_tex;   // OBJ texcoord, -1 = none
    std::vector<int64_t> v_key;   // OBJ normal (>= 0) or -1 - smoothing group (generated)
    std::vector<int32_t> v_next;  // next vertex using the same position
    std::vector<int32_t> v_slot;  // smoothing slot (generated normals), -1 = none
    v_pos.reserve(guess);
    v_tex.reserve(guess);
    v_key.reserve(guess);
    v_next.reserve(guess);
    v_slot.reserve(guess);
    std::vector<uint32_t> s_group;  // smoothing slots: (position, group) -> summed face normals
    std::vector<int32_t> s_next;
    std::vector<Vec3> s_sum;
    bool any_uv = false;

    auto slot_for = [&](uint32_t pos, uint32_t group) -> int32_t {
        int walked = 0;
        for (int32_t s = scratch.slot_head[pos]; s >= 0 && walked < kMaxChain;
             s = s_next[static_cast<size_t>(s)], ++walked)
            if (s_group[static_cast<size_t>(s)] == group) return s;
        auto s = static_cast<int32_t>(s_group.size());
        s_group.push_back(group);
        s_next.push_back(scratch.slot_head[pos]);
        s_sum.push_back(Vec3(0.0f));
        scratch.slot_head[pos] = s;
        return s;
    };

    for (size_t i = 0; i < nfaces; ++i) {
        const size_t f = face_at(i);
        const tinyobj::index_t* idx = &m.indices[3 * f];
        bool in_range = true, finite = true;
        for (int k = 0; k < 3; ++k) {
            const int64_t vi = idx[k].vertex_index;
            if (vi < 0 || vi >= nv)
                in_range = false;
            else if (!ok.position[static_cast<size_t>(vi)])
                finite = false;
        }
        if (!in_range) {
            ++stats.bad_index_faces;
            continue;
        }
        if (!finite) {
            ++stats.bad_position_faces;
            continue;
        }
        Vec3 p[3];
        for (int k = 0; k < 3; ++k) {
            const float* q = &a.vertices[3 * static_cast<size_t>(idx[k].vertex_index)];
            p[k] = Vec3(q[0], q[1], q[2]);
        }
        const Vec3 fn = glm::cross(p[1] - p[0], p[2] - p[0]);  // |fn| = 2 x area
        const uint32_t group = has_groups && !smooth_all ? m.smoothing_group_ids[f] : 0u;
        const bool flat = !smooth_all && group == 0;

        for (int k = 0; k < 3; ++k) {
            const auto pos = static_cast<uint32_t>(idx[k].vertex_index);
            const int64_t ni = idx[k].normal_index, ti = idx[k].texcoord_index;
            const bool has_n = ni >= 0 && ni < nn && ok.normal[static_cast<size_t>(ni)];
            const bool has_t = ti >= 0 && ti < nt && ok.texcoord[static_cast<size_t>(ti)];
            if (ni != -1 && !has_n) ++stats.bad_normal_refs;
            if (ti != -1 && !has_t) ++stats.bad_texcoord_refs;
            const int32_t tex = has_t ? static_cast<int32_t>(ti) : -1;
            const int64_t key = has_n ? ni : -1 - int64_t(group);
            const bool shared = has_n || !flat;  // flat generated vertices belong to one face

            int32_t found = -1;
            if (shared) {
                int walked = 0;
                for (int32_t v = scratch.vertex_head[pos]; v >= 0 && walked < kMaxChain;
                     v = v_next[static_cast<size_t>(v)], ++walked) {
                    if (v_tex[static_cast<size_t>(v)] == tex &&
                        v_key[static_cast<size_t>(v)] == key) {
                        found = v;
                        break;
                    }
                }
            }
            if (found < 0) {
                found = static_cast<int32_t>(out.positions.size());
                out.positions.push_back(p[k]);
                if (has_n) {
                    // In double: a tiny but valid float normal must not underflow to 0/0.
                    const float* q = &a.normals[3 * static_cast<size_t>(ni)];
                    out.normals.push_back(Vec3(glm::normalize(glm::dvec3(q[0], q[1], q[2]))));
                } else {
                    // Flat: this face's normal now; smooth: summed below, filled at the end.
                    const float len = glm::length(fn);
                    out.normals.push_back(flat && len > 0.0f ? fn / len : Vec3(0.0f, 0.0f, 1.0f));
                }
                if (has_t && !any_uv) {
                    out.uvs.reserve(out.positions.capacity());
                    out.uvs.resize(out.positions.size() - 1, Vec2(0.0f));
                    any_uv = true;
                }
                if (any_uv) {
                    const float* q = has_t ? &a.texcoords[2 * static_cast<size_t>(ti)] : nullptr;
                    out.uvs.push_back(q ? Vec2(q[0], 1.0f - q[1])
                                        : Vec2(0.0f));  // OBJ bottom-left -> top-left
                }
                if (has_colors) {
                    const float* c = &a.colors[3 * static_cast<size_t>(pos)];
                    out.colors.push_back(Vec4(clamp01(c[0]), clamp01(c[1]), clamp01(c[2]), 1.0f));
                }
                v_pos.push_back(pos);
                v_tex.push_back(tex);
                v_key.push_back(key);
                v_slot.push_back(!has_n && !flat ? slot_for(pos, group) : -1);
                v_next.push_back(shared ? scratch.vertex_head[pos] : -1);
                if (shared) scratch.vertex_head[pos] = found;
            }
            out.indices.push_back(static_cast<uint32_t>(found));
            const int32_t slot = v_slot[static_cast<size_t>(found)];
            if (slot >= 0) s_sum[static_cast<size_t>(slot)] += fn;
        }
    }

    // Smooth generated normals. A sum that cancels out (a sheet folded onto itself, or only
    // degenerate faces) takes the normal of the first non-degenerate face using the vertex.
    bool cancelled = false;
    for (size_t v = 0; v < v_slot.size(); ++v) {
        if (v_slot[v] < 0) continue;
        const Vec3 sum = s_sum[static_cast<size_t>(v_slot[v])];
        const float len = glm::length(sum);
        if (len > 0.0f && std::isfinite(len))
            out.normals[v] = sum / len;
        else
            cancelled = true;
    }
    if (cancelled) {
        std::vector<uint8_t> fixed(out.positions.size(), 0);
        for (size_t t = 0; t + 2 < out.indices.size(); t += 3) {
            const uint32_t* tri = &out.indices[t];
            const Vec3 fn = glm::cross(out.positions[tri[1]] - out.positions[tri[0]],
                                       out.positions[tri[2]] - out.positions[tri[0]]);
            const float len = glm::length(fn);
            if (!(len > 0.0f) || !std::isfinite(len)) continue;
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = tri[k];
                if (fixed[v] || v_slot[v] < 0) continue;
                const float sl = glm::length(s_sum[static_cast<size_t>(v_slot[v])]);
                if (sl > 0.0f && std::isfinite(sl)) continue;
                out.normals[v] = fn / len;
                fixed[v] = 1;
            }
        }
    }
    for (uint32_t pos : v_pos) scratch.vertex_head[pos] = scratch.slot_head[pos] = -1;
    return out;
}

/// tinyobjloader's output with every face a triangle (it triangulates already; this is only a
/// guard so the mesh builder can assume three corners per face).
void ensure_triangles(tinyobj::mesh_t& m) {
    bool all3 = true;
    for (unsigned char n : m.num_face_vertices) all3 = all3 && n == 3;
    if (all3 && m.indices.size() == 3 * m.num_face_vertices.size()) return;
    tinyobj::mesh_t t;
    size_t off = 0;
    for (size_t f = 0; f < m.num_face_vertices.size(); ++f) {
        const size_t n = m.num_face_vertices[f];
        if (off + n > m.indices.size()) break;
        for (size_t k = 1; k + 1 < n; ++k) {  // fan
            t.indices.push_back(m.indices[off]);
            t.indices.push_back(m.indices[off + k]);
            t.indices.push_back(m.indices[off + k + 1]);
            t.num_face_vertices.push_back(3);
            t.material_ids.push_back(f < m.material_ids.size() ? m.material_ids[f] : -1);
            t.smoothing_group_ids.push_back(
                f < m.smoothing_group_ids.size() ? m.smoothing_group_ids[f] : 0);
        }
        off += n;
    }
    m = std::move(t);
}

// ------------------------------------------------------------------------------------------
// Textures

/// Linear [0,1] to the sRGB encoding (for float images used in 8-bit sRGB composites).
float linear_to_srgb(float x) {
    x = std::clamp(x, 0.0f, 1.0f);
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

/// Channel c of pixel (x, y), 0..255 (floats clamped, optionally sRGB-encoded).
uint8_t pixel_u8(const Image& img, int x, int y, int c, bool srgb = false) {
    const size_t i =
        (static_cast<size_t>(y) * static_cast<size_t>(img.width) + static_cast<size_t>(x)) *
            static_cast<size_t>(img.channels) +
        static_cast<size_t>(c);
    if (!img.is_float()) return i < img.u8.size() ? img.u8[i] : 0;
    float v = i < img.f32.size() ? img.f32[i] : 0.0f;
    if (!std::isfinite(v)) v = 0.0f;
    v = srgb ? linear_to_srgb(v) : std::clamp(v, 0.0f, 1.0f);
    return static_cast<uint8_t>(std::lround(v * 255.0f));
}

bool image_valid(const Image& img) {
    if (img.width <= 0 || img.height <= 0 || img.channels < 1 || img.channels > 4) return false;
    const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height) *
                     static_cast<size_t>(img.channels);
    return img.is_float() ? img.f32.size() >= n : img.u8.size() >= n;
}

/// Which channel of `img` holds a scalar map: the -imfchan option when given (r, g, b, m =
/// matte/alpha, l = luminance: -1), else alpha for alpha maps that have one, else red.
int scalar_channel(const Image& img, const std::string& statement, char imfchan, bool alpha_map) {
    const bool explicit_chan = statement.find("-imfchan") != std::string::npos;
    const bool has_alpha = img.channels == 2 || img.channels == 4;
    if (explicit_chan) {
        switch (imfchan) {
            case 'r':
                return 0;
            case 'g':
                return std::min(1, img.channels - 1);
            case 'b':
                return std::min(2, img.channels - 1);
            case 'm':
                return has_alpha ? img.channels - 1 : 0;
            case 'l':
                return img.channels >= 3 ? -1 : 0;
            default:
                break;
        }
    }
    return alpha_map && has_alpha ? img.channels - 1 : 0;
}

uint8_t scalar_at(const Image& img, int channel, int x, int y) {
    if (channel >= 0) return pixel_u8(img, x, y, channel);
    float l = 0.2126f * float(pixel_u8(img, x, y, 0)) + 0.7152f * float(pixel_u8(img, x, y, 1)) +
              0.0722f * float(pixel_u8(img, x, y, 2));
    return static_cast<uint8_t>(std::lround(l));
}

/// The sources of a packed image: each output channel from (image, channel), or a constant.
struct PackSource {
    const Image* image = nullptr;
    int channel = 0;    ///< -1 = luminance
    bool srgb = false;  ///< float source into an sRGB slot
    uint8_t constant = 255;
};
struct PackRequest {
    std::string name;
    int channels = 3;
    PackSource src[4];
};

/// Packs scalar and colour maps into one 8-bit image at the largest source size (nearest).
Image pack_image(const PackRequest& req) {
    Image out;
    out.name = req.name;
    out.width = out.height = 1;
    for (const PackSource& s : req.src)
        if (s.image) {
            out.width = std::max(out.width, s.image->width);
            out.height = std::max(out.height, s.image->height);
        }
    out.channels = req.channels;
    out.u8.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) *
                  static_cast<size_t>(out.channels));
    size_t i = 0;
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < out.channels; ++c) {
                const PackSource& s = req.src[c];
                uint8_t v = s.constant;
                if (s.image) {
                    int sx = static_cast<int>(int64_t(x) * s.image->width / out.width);
                    int sy = static_cast<int>(int64_t(y) * s.image->height / out.height);
                    v = s.channel < 0
                            ? scalar_at(*s.image, -1, sx, sy)
                            : pixel_u8(*s.image, sx, sy, std::min(s.channel, s.image->channels - 1),
                                       s.srgb);
                }
                out.u8[i++] = v;
            }
    return out;
}

/// Images and textures of the scene, each file loaded once.
class TextureCache {
  public:
    TextureCache(SceneDesc& scene, Diagnostics& diag) : scene_(scene), diag_(diag) {}

    /// The image for a texture statement of `mtl` (path relative to the MTL file). A file that
    /// cannot be found or decoded becomes the missing-texture placeholder, with a warning.
    ImageId image(const std::string& written, const MtlInfo& mtl, int line,
                  bool* loaded = nullptr) {
        std::string path = resolve(written, mtl.file);
        auto it = images_.find(path);
        if (it != images_.end()) {
            if (loaded) *loaded = loaded_.count(it->second) > 0;
            return it->second;
        }
        std::error_code ec;
        ImageId id = -1;
        if (!fs::is_regular_file(path, ec)) {
            diag_.warning({mtl.file, line}, "texture '" + written + "' not found (looked for " +
                                                path + "); using the missing-texture placeholder");
        } else {
            ImageLoadResult r = load_image_file(path);
            if (r.image && image_valid(*r.image)) {
                r.image->name = path;
                id = scene_.add_image(std::move(*r.image));
                loaded_.insert(id);
            } else {
                diag_.warning({mtl.file, line}, "texture '" + written + "' could not be read (" +
                                                    (r.error.empty() ? "invalid image" : r.error) +
                                                    "); using the missing-texture placeholder");
            }
        }
        if (id < 0) id = scene_.add_image(make_missing_texture_image(path));
        images_[path] = id;
        if (loaded) *loaded = loaded_.count(id) > 0;
        return id;
    }

    TextureId texture(ImageId image, WrapMode wrap) {
        auto key = std::make_pair(image, static_cast<int>(wrap));
        auto it = textures_.find(key);
        if (it != textures_.end()) return it->second;
        TextureDesc t;
        t.name = scene_.images[static_cast<size_t>(image)].name;
        t.image = image;
        t.wrap_s = t.wrap_t = wrap;
        TextureId id = scene_.add_texture(std::move(t));
        textures_[key] = id;
        return id;
    }

    /// A packed image (metallic-roughness, colour + alpha), made once per name. The request's
    /// images are read before the new one is added.
    ImageId packed(const PackRequest& req) {
        auto it = composites_.find(req.name);
        if (it != composites_.end()) return it->second;
        ImageId id = scene_.add_image(pack_image(req));
        composites_[req.name] = id;
        return id;
    }

    const Image& get(ImageId id) const { return scene_.images[static_cast<size_t>(id)]; }

    /// Drops an image that turned out to be unneeded, when nothing else can refer to it yet
    /// (it is the newest image and has no texture).
    void discard(ImageId id) {
        if (id < 0 || static_cast<size_t>(id) + 1 != scene_.images.size()) return;
        for (const auto& [key, tid] : textures_)
            if (key.first == id) return;
        for (auto it = images_.begin(); it != images_.end(); ++it)
            if (it->second == id) {
                images_.erase(it);
                break;
            }
        loaded_.erase(id);
        scene_.images.pop_back();
    }

    /// Texture paths are relative to the MTL file. Windows separators are accepted, and a path
    /// that does not exist is retried as a bare file name next to the MTL file (models are often
    /// exported with absolute paths of another machine).
    static std::string resolve(std::string written, const std::string& mtl_file) {
        std::replace(written.begin(), written.end(), '\\', '/');
        const fs::path dir = fs::path(mtl_file).parent_path();
        fs::path p = dir / fs::path(written);
        std::error_code ec;
        if (!fs::is_regular_file(p, ec)) {
            fs::path alt = dir / fs::path(written).filename();
            if (fs::is_regular_file(alt, ec)) p = alt;
        }
        return p.lexically_normal().string();
    }

  private:
    SceneDesc& scene_;
    Diagnostics& diag_;
    std::map<std::string, ImageId> images_, composites_;
    std::set<ImageId> loaded_;
    std::map<std::pair<ImageId, int>, TextureId> textures_;
};

/// Whether an image looks like a tangent-space normal map: mostly blue (z up), red and green
/// around the middle, not grey. Sampled on a grid of at most 64 x 64 pixels.
bool looks_like_normal_map(const Image& img) {
    if (img.channels < 3) return false;
    double r = 0.0, g = 0.0, b = 0.0, grey = 0.0;
    int n = 0;
    const int sx = std::max(1, img.width / 64), sy = std::max(1, img.height / 64);
    for (int y = 0; y < img.height; y += sy)
        for (int x = 0; x < img.width; x += sx) {
            int pr = pixel_u8(img, x, y, 0), pg = pixel_u8(img, x, y, 1),
                pb = pixel_u8(img, x, y, 2);
            r += pr;
            g += pg;
            b += pb;
            grey += (std::abs(pr - pb) < 8 && std::abs(pg - pb) < 8) ? 1.0 : 0.0;
            ++n;
        }
    if (n == 0) return false;
    r /= 255.0 * n;
    g /= 255.0 * n;
    b /= 255.0 * n;
    return b > 0.6 && r > 0.3 && r < 0.7 && g > 0.3 && g < 0.7 && grey / n < 0.5;
}

// ------------------------------------------------------------------------------------------
// Materials

Vec3 rgb(const float c[3]) { return Vec3(c[0], c[1], c[2]); }

/// Clamps a reflectance colour to [0,1] (NaN to 0), warning when it changed.
Vec3 color01(const float c[3], const MtlInfo& info, const char* key, Diagnostics& diag) {
    Vec3 v = rgb(c), r(clamp01(v.x), clamp01(v.y), clamp01(v.z));
    if (r != v)
        diag.warning({info.file, info.line_of(key)},
                     "material '" + info.name + "': " + key + " clamped to [0,1]");
    return r;
}

TextureSlot make_slot(TextureId tex, const tinyobj::texture_option_t& opt) {
    TextureSlot s;
    s.texture = tex;
    // OBJ's -s/-o act on bottom-left UVs: u' = s u + o. With v_top = 1 - v_obj that becomes
    // v_top' = s v_top + (1 - s - o), a KHR_texture_transform scale and offset.
    const float su = std::isfinite(opt.scale[0]) ? opt.scale[0] : 1.0f;
    const float sv = std::isfinite(opt.scale[1]) ? opt.scale[1] : 1.0f;
    const float ou = std::isfinite(opt.origin_offset[0]) ? opt.origin_offset[0] : 0.0f;
    const float ov = std::isfinite(opt.origin_offset[1]) ? opt.origin_offset[1] : 0.0f;
    s.transform.scale = Vec2(su, sv);
    s.transform.offset = Vec2(ou, 1.0f - sv - ov);
    return s;
}

WrapMode wrap_of(const tinyobj::texture_option_t& opt) {
    return opt.clamp ? WrapMode::ClampToEdge : WrapMode::Repeat;
}

/// The Ns -> roughness mapping most OBJ importers use: roughness = sqrt(2 / (Ns + 2)), the
/// Blinn-Phong exponent to microfacet width relation of Walter et al. 2007 (Ns = 2 / a^2 - 2),
/// with the width taken as the roughness. Ns 0 -> 1, Ns 10 -> 0.41, Ns 100 -> 0.14,
/// Ns 1000 -> 0.045. (Reading the width as roughness^2 instead would give rougher surfaces.)
float roughness_from_ns(float ns) {
    if (!std::isfinite(ns) || ns < 0.0f) ns = 0.0f;
    return std::sqrt(2.0f / (ns + 2.0f));
}

/// Converts one tinyobjloader material. The mapping (MTL has no physically based model, so
/// these are conventions, the common ones where there is one):
/// - Kd -> base_color (clamped). No Kd: 1 with map_Kd (the texture unmodulated), else PTCR's
///   0.8 grey. map_Kd -> base_color_texture (sRGB).
/// - Ks -> specular layer: specular = luminance(Ks) clamped to [0,1], specular_color = Ks over
///   its largest component (the tint). Ks absent or black: no specular layer.
/// - Roughness: Pr when given, else from Ns by roughness_from_ns, else 1.
/// - Pm -> metallic, Ps -> sheen colour (grey, sheen roughness 0.5), Pc -> clearcoat,
///   Pcr -> clearcoat_roughness, all clamped to [0,1]. aniso/anisor are ignored.
/// - Ni -> ior when in [1, 5] (Ni < 1 or absurd values come from exporters writing 0 or
///   garbage; they are warned about and 1.5 kept).
/// - d, or Tr as 1 - d (tinyobjloader: d wins when both are given) -> alpha; alpha < 1 sets
///   alpha_mode Blend. Tr 1 alone (alpha 0) is taken as an exporter writing opacity into Tr,
///   with a warning, and left opaque.
/// - Ke -> emission (front side only). map_Ke -> emissive_texture (Ke 1 when only the map is
///   given). Without Ke, an ambient Ka above 1 is read as emission, as in Embree's
///   cornell_box.mtl, with a warning.
/// - Glass, i.e. transmission 1, thickness 1 (a solid that refracts), specular 1 (full
///   dielectric Fresnel), alpha 1, base colour = the Tf filter (white without one; Kd is
///   ignored), when the material is clearly glass:
///     illum 4, 6 or 7 (the spec's glass and refraction models), or
///     illum 5 (Fresnel ray-traced reflection) with Tf as a real filter or d < 1, or
///     Tf as a real filter together with Ni > 1,
///   where "a real filter" is a Tf (or Kt) that is neither black nor white: exporters such as
///   3ds Max write Tf 1 1 1 and Ni 1.5 on every opaque material.
/// - Textures: map_Pr and map_Pm are packed into the metallic-roughness texture (G and B);
///   map_d becomes the base colour texture's alpha (packed with map_Kd when the files differ)
///   with alpha_mode Mask (cut-outs), or Blend when d < 1 as well; norm -> normal_texture
///   (scale from -bm). map_Bump/bump is a height map in the spec and PTCR has no bump
///   mapping: it is used as a normal map only when its pixels look like one (mostly blue,
///   red and green around 0.5), or, when it cannot be decoded, when the statement has -bm
///   (Blender writes normal maps as `map_Bump -bm s file`) or the file name says normal/nrm;
///   otherwise it is ignored with a warning. map_Ka, map_Ks, map_Ns, map_Ps, disp and refl
///   are ignored with a warning. -s and -o become the texture transform, -clamp on selects
///   clamp-to-edge; other options are ignored.
MaterialDesc convert_material(const tinyobj::material_t& tm, const MtlInfo& info, TextureCache& tex,
                              Diagnostics& diag) {
    MaterialDesc m;
    m.name = tm.name;
    const std::string what = "material '" + m.name + "'";
    auto warn = [&](const char* key, const std::string& msg) {
        diag.warning({info.file, info.line_of(key)}, what + ": " + msg);
    };

    // Base colour.
    if (info.has("Kd"))
        m.base_color = color01(tm.diffuse, info, "Kd", diag);
    else if (!tm.diffuse_texname.empty())
        m.base_color = Vec3(1.0f);
    else
        m.base_color = Vec3(0.8f);

    // Specular layer and roughness.
    const Vec3 ks = info.has("Ks") ? color01(tm.specular, info, "Ks", diag) : Vec3(0.0f);
    const float ks_max = max_component(ks);
    if (ks_max > 0.0f) {
        m.specular = clamp01(luminance(ks));
        m.specular_color = ks / ks_max;
    }
    if (info.has("Pr"))
        m.roughness = clamp01(tm.roughness);
    else if (info.has("Ns"))
        m.roughness = roughness_from_ns(tm.shininess);
    else
        m.roughness = 1.0f;
    if (info.has("Pm")) m.metallic = clamp01(tm.metallic);
    if (info.has("Ps")) {
        m.sheen_color = Vec3(clamp01(tm.sheen));
        m.sheen_roughness = 0.5f;
    }
    if (info.has("Pc")) m.clearcoat = clamp01(tm.clearcoat_thickness);
    if (info.has("Pcr")) m.clearcoat_roughness = clamp01(tm.clearcoat_roughness);

    // Index of refraction.
    const bool has_ni = info.has("Ni");
    if (has_ni) {
        if (std::isfinite(tm.ior) && tm.ior >= 1.0f && tm.ior <= 5.0f)
            m.ior = tm.ior;
        else
            warn("Ni", "Ni " + std::to_string(tm.ior) +
                           " is not a usable index of refraction; using 1.5");
    }

    // Emission.
    if (info.has("Ke")) {
        Vec3 e = rgb(tm.emission);
        Vec3 c(std::isfinite(e.x) ? std::max(e.x, 0.0f) : 0.0f,
               std::isfinite(e.y) ? std::max(e.y, 0.0f) : 0.0f,
               std::isfinite(e.z) ? std::max(e.z, 0.0f) : 0.0f);
        if (c != e) warn("Ke", "negative or non-finite Ke set to 0");
        m.emission = c;
    } else if (info.has("Ka") && max_component(rgb(tm.ambient)) > 1.0f &&
               is_finite(rgb(tm.ambient))) {
        m.emission = glm::max(rgb(tm.ambient), Vec3(0.0f));
        warn("Ka", "Ka above 1 read as emission (no Ke given)");
    }
    m.two_sided_emission = false;

    // Transparency and glass.
    const bool has_d = info.has("d"), has_tr = info.has("Tr");
    float alpha = (has_d || has_tr) ? tm.dissolve : 1.0f;
    if (!std::isfinite(alpha)) alpha = 1.0f;
    if (has_tr && !has_d && alpha <= 0.0f) {
        warn("Tr",
             "Tr 1 would make the material invisible; taken as opacity (as some exporters "
             "write it) and left opaque");
        alpha = 1.0f;
    }
    alpha = clamp01(alpha);
    const char* tf_key = info.has("Tf") ? "Tf" : (info.has("Kt") ? "Kt" : nullptr);
    const Vec3 tf = tf_key ? color01(tm.transmittance, info, tf_key, diag) : Vec3(0.0f);
    const bool tf_filter =
        tf_key && max_component(tf) > 0.0f && std::min({tf.x, tf.y, tf.z}) < 1.0f;
    const int illum = info.has("illum") ? tm.illum : -1;
    const bool glass = illum == 4 || illum == 6 || illum == 7 ||
                       (illum == 5 && (tf_filter || alpha < 1.0f)) ||
                       (tf_filter && has_ni && tm.ior > 1.0f);
    if (glass) {
        m.transmission = 1.0f;
        m.thickness = 1.0f;
        m.specular = 1.0f;
        m.specular_color = Vec3(1.0f);
        m.base_color = tf_key && max_component(tf) > 0.0f ? tf : Vec3(1.0f);
        m.alpha = 1.0f;
    } else {
        m.alpha = alpha;
        if (alpha < 1.0f) m.alpha_mode = AlphaMode::Blend;
    }
    if (info.has("aniso") || info.has("anisor"))
        diag.info({info.file, info.line_of("aniso")},
                  what + ": anisotropy (aniso, anisor) is not supported; ignored");

    // Textures.
    auto statement = [&](const char* key) -> std::string {
        const MtlStatement* s = info.find(key);
        return s ? s->rest : std::string();
    };
    ImageId base_img = -1;
    if (!tm.diffuse_texname.empty())
        base_img = tex.image(tm.diffuse_texname, info, info.line_of("map_Kd"));
    if (!tm.alpha_texname.empty()) {
        ImageId a_img = tex.image(tm.alpha_texname, info, info.line_of("map_d"));
        const Image& ai = tex.get(a_img);
        const bool same_with_alpha = a_img == base_img && (ai.channels == 2 || ai.channels == 4);
        if (!same_with_alpha) {
            PackRequest req;
            req.name = (base_img >= 0 ? tex.get(base_img).name + " + " : std::string()) + ai.name +
                       " (alpha)";
            req.channels = 4;
            if (base_img >= 0) {
                const Image& bi = tex.get(base_img);
                for (int c = 0; c < 3; ++c) req.src[c] = {&bi, bi.channels >= 3 ? c : 0, true, 255};
            }
            req.src[3] = {&ai,
                          scalar_channel(ai, statement("map_d"), tm.alpha_texopt.imfchan, true),
                          false, 255};
            base_img = tex.packed(req);
        }
        if (!glass) m.alpha_mode = m.alpha < 1.0f ? AlphaMode::Blend : AlphaMode::Mask;
    }
    if (base_img >= 0)
        m.base_color_texture =
            make_slot(tex.texture(base_img, wrap_of(tm.diffuse_texopt)), tm.diffuse_texopt);

    if (!tm.roughness_texname.empty() || !tm.metallic_texname.empty()) {
        // Load both before taking references: adding an image may move scene.images.
        const ImageId r_id = tm.roughness_texname.empty()
                                 ? -1
                                 : tex.image(tm.roughness_texname, info, info.line_of("map_Pr"));
        const ImageId m_id = tm.metallic_texname.empty()
                                 ? -1
                                 : tex.image(tm.metallic_texname, info, info.line_of("map_Pm"));
        PackRequest req;
        req.channels = 3;
        std::string name;
        const tinyobj::texture_option_t* opt = &tm.roughness_texopt;
        if (r_id >= 0) {
            const Image& ri = tex.get(r_id);
            req.src[1] = {
                &ri, scalar_channel(ri, statement("map_Pr"), tm.roughness_texopt.imfchan, false),
                false, 255};
            name = ri.name;
            if (!info.has("Pr")) m.roughness = 1.0f;  // the map alone gives the roughness
        }
        if (m_id >= 0) {
            const Image& mi = tex.get(m_id);
            req.src[2] = {
                &mi, scalar_channel(mi, statement("map_Pm"), tm.metallic_texopt.imfchan, false),
                false, 255};
            name += (name.empty() ? "" : " + ") + mi.name;
            if (!info.has("Pm")) m.metallic = 1.0f;
            if (r_id < 0) opt = &tm.metallic_texopt;
        }
        req.name = name + " (metallic-roughness)";
        ImageId id = tex.packed(req);
        m.metallic_roughness_texture = make_slot(tex.texture(id, wrap_of(*opt)), *opt);
    }

    if (!tm.emissive_texname.empty()) {
        ImageId id = tex.image(tm.emissive_texname, info, info.line_of("map_Ke"));
        m.emissive_texture =
            make_slot(tex.texture(id, wrap_of(tm.emissive_texopt)), tm.emissive_texopt);
        if (!info.has("Ke")) m.emission = Vec3(1.0f);
    }

    if (!tm.normal_texname.empty()) {
        ImageId id = tex.image(tm.normal_texname, info, info.line_of("norm"));
        m.normal_texture = make_slot(tex.texture(id, wrap_of(tm.normal_texopt)), tm.normal_texopt);
        m.normal_texture.scale = std::isfinite(tm.normal_texopt.bump_multiplier)
                                     ? tm.normal_texopt.bump_multiplier
                                     : 1.0f;
    } else if (!tm.bump_texname.empty()) {
        const char* key =
            info.has("map_Bump") ? "map_Bump" : (info.has("map_bump") ? "map_bump" : "bump");
        // Without pixels to look at, the statement has to tell.
        const std::string lname = lower(tm.bump_texname);
        bool normal_map = statement(key).find("-bm") != std::string::npos ||
                          lname.find("normal") != std::string::npos ||
                          lname.find("nrm") != std::string::npos;
        ImageId id = -1;
        std::error_code ec;
        if (fs::is_regular_file(TextureCache::resolve(tm.bump_texname, info.file), ec)) {
            bool loaded = false;
            id = tex.image(tm.bump_texname, info, info.line_of(key), &loaded);
            if (loaded) normal_map = looks_like_normal_map(tex.get(id));
            if (!normal_map) tex.discard(id);
        } else if (normal_map) {
            id = tex.image(tm.bump_texname, info, info.line_of(key));  // placeholder, warned
        }
        if (normal_map) {
            m.normal_texture = make_slot(tex.texture(id, wrap_of(tm.bump_texopt)), tm.bump_texopt);
            m.normal_texture.scale = std::isfinite(tm.bump_texopt.bump_multiplier)
                                         ? tm.bump_texopt.bump_multiplier
                                         : 1.0f;
            diag.info({info.file, info.line_of(key)}, what + ": " + key + " '" + tm.bump_texname +
                                                          "' used as a tangent-space normal map");
        } else {
            warn(key, std::string(key) + " '" + tm.bump_texname +
                          "' is a height (bump) map; bump mapping is not supported yet, ignored");
        }
    }

    std::vector<std::string> ignored;
    for (const char* key :
         {"map_Ka", "map_Ks", "map_Ns", "map_Ps", "disp", "map_disp", "map_Disp", "refl"})
        if (info.has(key)) ignored.push_back(key);
    if (!ignored.empty())
        diag.warning({info.file, info.line_of(ignored.front().c_str())},
                     what + ": " + join(ignored) + " not supported; ignored");
    return m;
}

}  // namespace

LoadResult load_obj(const std::string& path) {
    LoadResult r;
    Diagnostics& diag = r.diagnostics;
    const FileLoc file_loc{path, 0};
    try {
        FileText text;
        if (!text.open(path)) {
            diag.error(file_loc, "cannot read the file");
            return r;
        }
        ObjScan scan = scan_obj(text.data(), text.size());

        // Parse; when tinyobjloader rejects an element line, comment the bad ones out and retry.
        tinyobj::attrib_t attrib;
        std::vector<tinyobj::shape_t> shapes;
        std::vector<tinyobj::material_t> materials;
        std::string warn, err;
        std::unique_ptr<MtlReader> reader;
        bool ok = false;
        for (int attempt = 0; attempt < 2 && !ok; ++attempt) {
            attrib = tinyobj::attrib_t();
            shapes.clear();
            materials.clear();
            warn.clear();
            err.clear();
            reader = std::make_unique<MtlReader>(path, scan.mtllibs);
            MemoryBuf buf(text.data(), text.size());
            std::istream in(&buf);
            ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, reader.get(),
                                  /*triangulate=*/true, /*default_vcols_fallback=*/false);
            if (!ok && attempt == 0) {
                text.make_writable();
                const Sanitized fix = comment_out_bad_elements(text.data(), text.size());
                if (fix.commented == 0 && fix.blanked == 0) break;
                if (fix.commented)
                    diag.warning({path, fix.first_line},
                                 plural(fix.commented, "face/line/point statement",
                                        "face/line/point statements") +
                                     " with a zero or non-numeric index skipped");
            }
        }
        if (!ok) {
            std::string msg = err.substr(0, err.find('\n'));
            diag.error({path, line_in_message(msg)},
                       "cannot parse: " + (msg.empty() ? "tinyobjloader failed" : msg));
            return r;
        }
        diag.append(reader->diag);

        // tinyobjloader's warnings, summarised; index problems are reported from our own checks.
        std::set<std::string> unknown_materials;
        size_t degenerate = 0, dropped = 0;
        {
            std::istringstream lines(warn);
            for (std::string msg; std::getline(lines, msg);) {
                if (msg.empty() || msg == ".") continue;
                if (msg.find("Degenerated face") != std::string::npos) {
                    ++degenerate;
                    continue;
                }
                if (msg.find("Face with invalid vertex index") != std::string::npos) {
                    ++dropped;  // a quad tinyobjloader skipped itself
                    continue;
                }
                if (msg.find("indices out of bounds") != std::string::npos ||
                    msg.find("Failed to load material file") != std::string::npos ||
                    msg.find("Material file [") != std::string::npos)
                    continue;
                size_t q = msg.find("material [ '");
                if (q != std::string::npos && msg.find("not found in .mtl") != std::string::npos) {
                    size_t b = q + 12, e = msg.find("' ]", b);
                    unknown_materials.insert(
                        msg.substr(b, e == std::string::npos ? std::string::npos : e - b));
                    continue;
                }
                diag.warning({path, line_in_message(msg)}, msg);
            }
        }
        if (degenerate)
            diag.warning(file_loc, plural(degenerate, "face", "faces") +
                                       " with fewer than 3 vertices skipped");
        if (!unknown_materials.empty()) {
            std::vector<std::string> names(unknown_materials.begin(), unknown_materials.end());
            diag.warning(file_loc, "usemtl names a material no MTL file defines (" + join(names) +
                                       "); those faces use the default grey diffuse material");
        }

        // Attribute values tinyobjloader accepted but that are unusable.
        AttribValidity valid = check_attributes(attrib, scan);
        if (valid.bad_positions) {
            int line = 0;
            for (size_t i = 0; i < valid.position.size() && !line; ++i)
                if (!valid.position[i] && i < scan.v_lines.size()) line = scan.v_lines[i];
            diag.warning(
                {path, line},
                plural(valid.bad_positions, "vertex has", "vertices have") +
                    " NaN, infinite or non-numeric coordinates; faces using them are skipped");
        }
        if (scan.short_v)
            diag.warning({path, scan.first_short_v_line},
                         plural(scan.short_v, "vertex has", "vertices have") +
                             " fewer than 3 coordinates (missing ones read as 0)");
        if (valid.bad_normals)
            diag.warning({path, scan.bad_vn.empty() ? 0 : scan.bad_vn.front().line},
                         plural(valid.bad_normals, "normal is", "normals are") +
                             " zero, NaN, infinite or non-numeric; generated normals used instead");
        if (valid.bad_texcoords)
            diag.warning(
                {path, scan.bad_vt.empty() ? 0 : scan.bad_vt.front().line},
                plural(valid.bad_texcoords, "texture coordinate is", "texture coordinates are") +
                    " NaN, infinite or non-numeric; (0, 0) used instead");

        SceneDesc scene;
        scene.name = fs::path(path).stem().string();

        // Materials, in tinyobjloader's order so its material ids index scene.materials.
        TextureCache textures(scene, diag);
        for (size_t i = 0; i < materials.size(); ++i) {
            MtlInfo fallback;
            const MtlInfo& info = i < reader->info.size() ? reader->info[i] : fallback;
            if (materials[i].name.empty()) materials[i].name = "material " + std::to_string(i);
            MtlInfo named = info;
            named.name = materials[i].name;
            scene.add_material(convert_material(materials[i], named, textures, diag));
        }

        // One object per (shape, material), each with its own mesh.
        MeshScratch scratch;
        BuildStats stats;
        size_t lines_points = 0;
        std::map<std::string, int> name_count;
        const std::string stem = scene.name;
        for (tinyobj::shape_t& shape : shapes) {
            lines_points += shape.lines.num_line_vertices.size() + shape.points.indices.size();
            tinyobj::mesh_t& mesh = shape.mesh;
            ensure_triangles(mesh);
            const size_t nf = mesh.num_face_vertices.size();
            if (nf == 0) continue;
            // Bucket faces by material, in order of first use (no list when there is one).
            std::vector<int> order;
            std::map<int, std::vector<uint32_t>> buckets;
            auto material_of = [&](size_t f) {
                int mat = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
                return (mat < 0 || static_cast<size_t>(mat) >= materials.size()) ? -1 : mat;
            };
            const int first_mat = material_of(0);
            bool single = true;
            for (size_t f = 1; f < nf && single; ++f) single = material_of(f) == first_mat;
            if (single) {
                order.push_back(first_mat);
            } else {
                for (size_t f = 0; f < nf; ++f) {
                    const int mat = material_of(f);
                    auto [it, inserted] = buckets.try_emplace(mat);
                    if (inserted) order.push_back(mat);
                    it->second.push_back(static_cast<uint32_t>(f));
                }
            }
            for (int mat : order) {
                MeshDesc md = build_mesh(attrib, mesh, single ? nullptr : &buckets[mat], valid,
                                         scratch, stats);
                if (!single) buckets[mat] = {};
                if (md.indices.empty()) continue;
                std::string name =
                    (shape.name.empty() ? stem : shape.name) + "/" +
                    (mat >= 0 ? materials[static_cast<size_t>(mat)].name : std::string("default"));
                if (int n = name_count[name]++; n > 0) name += " #" + std::to_string(n + 1);
                md.name = name;
                ObjectDesc o;
                o.name = name;
                o.shape = ShapeKind::Mesh;
                o.mesh = scene.add_mesh(std::move(md));
                o.material = mat;
                scene.add_object(std::move(o));
            }
        }

        stats.bad_index_faces += dropped;
        if (stats.bad_index_faces) {
            int line = first_out_of_range_face_line(text.data(), text.size());
            diag.warning({path, line}, plural(stats.bad_index_faces, "face", "faces") +
                                           " with out-of-range vertex indices skipped");
        }
        if (stats.bad_position_faces)
            diag.warning(file_loc,
                         plural(stats.bad_position_faces, "face", "faces") +
                             " skipped (vertices with NaN, infinite or non-numeric coordinates)");
        if (stats.bad_normal_refs)
            diag.warning(
                file_loc,
                plural(stats.bad_normal_refs, "face corner", "face corners") +
                    " with an out-of-range or unusable normal index; normals generated there");
        if (stats.bad_texcoord_refs)
            diag.warning(
                file_loc,
                plural(stats.bad_texcoord_refs, "face corner", "face corners") +
                    " with an out-of-range or unusable texture coordinate index; (0, 0) used");
        if (lines_points)
            diag.info(file_loc, plural(lines_points, "line/point element", "line/point elements") +
                                    " ignored (PTCR renders surfaces only)");

        // An OBJ without faces cannot be rendered; say what was there instead.
        if (scene.objects.empty()) {
            std::string what;
            if (scan.statements == 0)
                what = "empty file: no vertices or faces";
            else if (attrib.vertices.empty() && scan.faces == 0)
                what = "no vertices or faces (is this an OBJ file?)";
            else if (scan.faces == 0)
                what = "no faces (" + plural(attrib.vertices.size() / 3, "vertex", "vertices") +
                       " only)";
            else
                what = "no usable faces: all " + plural(scan.faces, "face was", "faces were") +
                       " skipped";
            diag.error(file_loc, what);
            return r;
        }
        r.scene = std::move(scene);
    } catch (const std::bad_alloc&) {
        diag.error(file_loc, "out of memory while loading");
        r.scene.reset();
    } catch (const std::exception& e) {
        diag.error(file_loc, std::string("cannot load: ") + e.what());
        r.scene.reset();
    } catch (...) {
        diag.error(file_loc, "cannot load: unexpected failure");
        r.scene.reset();
    }
    return r;
}

}  // namespace ptcr

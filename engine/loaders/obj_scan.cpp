// The OBJ importer's own pass over the text: what tinyobjloader reads silently wrong (NaN,
// non-numeric coordinates, short vertices), where each statement is, and the repair that lets
// it parse a file with broken face statements (engine/loaders/obj_internal.h).
#include <cstring>

#include "engine/loaders/obj_internal.h"
#include "engine/loaders/text_util.h"

namespace ptcr::obj {

using text::for_each_line;
using text::is_blank;
using text::skip_blanks;

namespace {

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

}  // namespace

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

}  // namespace ptcr::obj

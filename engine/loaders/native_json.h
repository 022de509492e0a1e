#pragma once
// Internals of the native scene reader: JSON paths and their file lines, and the checked value
// reader every part of the format goes through (types, finiteness, ranges, indices, unknown
// keys; each error names the file, the line and the path). Not part of the engine's API.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/math.h"

namespace ptcr::native {

using json = nlohmann::json;

/// The JSON path of a member or an array element of `ptr` ("/objects" -> "/objects/3").
std::string child(const std::string& ptr, const std::string& key);
std::string child(const std::string& ptr, size_t index);

/// "/objects/3/material" -> "objects[3].material", for messages.
std::string display(const std::string& ptr);

/// The 1-based line of byte offset `pos` (nlohmann counts bytes from 1).
int line_of(const std::string& text, size_t pos);

/// Maps JSON paths to 1-based lines: the line of each object key, and of each array element
/// that is itself an object or array. nlohmann reports no positions for valid documents, so
/// this re-scans the (already validated) text. Iterative: nesting depth cannot overflow it.
class LineMap {
  public:
    explicit LineMap(const std::string& text);
    /// The line of `ptr`, else of its nearest recorded ancestor, else 0.
    int line(std::string ptr) const;

  private:
    std::map<std::string, int> lines_;
};

class Reader {
  public:
    Reader(std::string file, const std::string& text, Diagnostics& d);

    FileLoc at(const std::string& ptr) const { return {file_, lines_.line(ptr)}; }
    void error(const std::string& ptr, const std::string& msg);
    void warning(const std::string& ptr, const std::string& msg);
    const std::string& file() const { return file_; }
    Diagnostics& diag() { return diag_; }

    /// Warns about every key of `obj` not in `known`, a range of key names (typos would
    /// otherwise pass silently).
    template <class Keys>
    void check_keys(const json& obj, const std::string& ptr, const Keys& known) {
        for (const auto& [key, value] : obj.items()) {
            bool ok = false;
            for (const char* k : known) ok = ok || key == k;
            if (!ok) warning(child(ptr, key), "unknown key '" + key + "' (ignored)");
        }
    }
    bool is_object(const json& j, const std::string& ptr);
    /// obj[key] or null when absent.
    static const json* member(const json& obj, const char* key) {
        auto it = obj.find(key);
        return it == obj.end() ? nullptr : &*it;
    }

    bool number(const json& v, const std::string& p, double& out);
    bool number_f(const json& v, const std::string& p, float& out);
    void get(const json& o, const std::string& p, const char* key, float& out);
    void get(const json& o, const std::string& p, const char* key, double& out);
    void get(const json& o, const std::string& p, const char* key, bool& out);
    void get(const json& o, const std::string& p, const char* key, std::string& out);
    void get_int(const json& o, const std::string& p, const char* key, int& out, int lo, int hi);
    /// An index into an array of `count` entries (`what` names it), or -1 for none.
    void get_index(const json& o, const std::string& p, const char* key, int& out, size_t count,
                   const char* what);
    template <size_t N>
    void get_enum(const json& o, const std::string& p, const char* key, int& out,
                  const char* const (&names)[N]) {
        const json* v = member(o, key);
        if (!v) return;
        std::string list;
        for (const char* n : names) list += (list.empty() ? "" : ", ") + std::string(n);
        if (v->is_string())
            for (size_t i = 0; i < N; ++i)
                if (v->get<std::string>() == names[i]) {
                    out = static_cast<int>(i);
                    return;
                }
        error(child(p, key), "expected one of " + list + ", found " + v->dump());
    }
    /// A fixed-size array of numbers (vectors).
    template <typename T, int N>
    void get_vec(const json& o, const std::string& p, const char* key, glm::vec<N, T>& out) {
        const json* v = member(o, key);
        if (!v) return;
        std::string kp = child(p, key);
        if (!v->is_array() || v->size() != static_cast<size_t>(N))
            return error(kp, "expected an array of " + std::to_string(N) + " numbers");
        glm::vec<N, T> r(T(0));
        for (int i = 0; i < N; ++i) {
            double d = 0.0;
            if (!number((*v)[static_cast<size_t>(i)], kp, d)) return;
            if constexpr (std::is_same_v<T, float>) {
                if (std::fabs(d) > static_cast<double>(std::numeric_limits<float>::max()))
                    return error(kp, "number out of range");
            }
            r[i] = static_cast<T>(d);
        }
        out = r;
    }
    /// A flat array of floats whose length is a multiple of `components`.
    bool float_array(const json& o, const std::string& p, const char* key, int components,
                     std::vector<float>& out);
    /// A transform: 16 numbers (column-major) or {translation, rotation_deg, scale}.
    void get_transform(const json& o, const std::string& p, const char* key, Mat4d& out);

  private:
    /// obj[key] as a finite number `d` (`kp` is its path), or null when absent or not one.
    const json* number_member(const json& o, const std::string& p, const char* key,
                              std::string& kp, double& d);

    std::string file_;
    LineMap lines_;
    Diagnostics& diag_;
};

/// An array member of the top level (absent = empty), or null after an error.
const json* top_array(Reader& rd, const json& root, const char* key);

/// Medium coefficients must be >= 0 and the Henyey-Greenstein g inside (-1, 1).
void check_medium(Reader& rd, const json& o, const std::string& p, const char* sigma_key,
                  const Vec3& sigma, const char* g_key, float g);

}  // namespace ptcr::native

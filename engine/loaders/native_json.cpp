// JSON paths, their file lines, and the checked value reader of the native scene format.
#include "engine/loaders/native_json.h"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

namespace ptcr::native {

std::string child(const std::string& ptr, const std::string& key) { return ptr + "/" + key; }
std::string child(const std::string& ptr, size_t index) {
    return ptr + "/" + std::to_string(index);
}

std::string display(const std::string& ptr) {
    std::string out;
    size_t i = 0;
    while (i < ptr.size()) {
        size_t j = ptr.find('/', i + 1);
        std::string seg = ptr.substr(i + 1, j == std::string::npos ? std::string::npos : j - i - 1);
        bool numeric = !seg.empty() && seg.find_first_not_of("0123456789") == std::string::npos;
        out += numeric ? "[" + seg + "]" : (out.empty() ? "" : ".") + seg;
        if (j == std::string::npos) break;
        i = j;
    }
    return out.empty() ? "(top level)" : out;
}

int line_of(const std::string& text, size_t pos) {
    size_t end = std::min(pos > 0 ? pos - 1 : 0, text.size());
    auto last = text.begin() + static_cast<std::ptrdiff_t>(end);
    return 1 + static_cast<int>(std::count(text.begin(), last, '\n'));
}

LineMap::LineMap(const std::string& text) {
    struct Frame { std::string ptr; bool array; size_t index; std::string key; };
    std::vector<Frame> stack;
    int line = 1;
    size_t i = 0, n = text.size();
    auto read_string = [&]() {  // at the opening quote; keys keep their escapes raw
        std::string s;
        for (++i; i < n && text[i] != '"'; ++i) {
            if (text[i] == '\\' && i + 1 < n) s += text[i++];
            s += text[i];
        }
        ++i;
        return s;
    };
    while (i < n) {
        char c = text[i];
        if (c == '\n') { ++line; ++i; continue; }
        if (c == ' ' || c == '\t' || c == '\r' || c == ':') { ++i; continue; }
        if (c == ',') {
            if (!stack.empty() && stack.back().array) ++stack.back().index;
            ++i;
            continue;
        }
        if (c == '}' || c == ']') {
            if (!stack.empty()) stack.pop_back();
            ++i;
            continue;
        }
        Frame* top = stack.empty() ? nullptr : &stack.back();
        if (top && !top->array && top->key.empty() && c == '"') {  // a key
            top->key = read_string();
            lines_[child(top->ptr, top->key)] = line;
            continue;
        }
        std::string ptr;  // the path of the value starting here
        if (top) ptr = top->array ? child(top->ptr, top->index) : child(top->ptr, top->key);
        if (top && !top->array) top->key.clear();  // next string in this object is a key
        if (c == '{' || c == '[') {
            if (top && top->array) lines_[ptr] = line;
            stack.push_back({ptr, c == '[', 0, {}});
            ++i;
        } else if (c == '"') {
            read_string();
        } else {
            const std::string_view ends(",]} \t\r\n");
            while (i < n && ends.find(text[i]) == std::string_view::npos) ++i;
        }
    }
}

int LineMap::line(std::string ptr) const {
    for (;;) {
        auto it = lines_.find(ptr);
        if (it != lines_.end()) return it->second;
        size_t slash = ptr.rfind('/');
        if (slash == std::string::npos || ptr.empty()) return 0;
        ptr.resize(slash);
    }
}

Reader::Reader(std::string file, const std::string& text, Diagnostics& d)
    : file_(std::move(file)), lines_(text), diag_(d) {}

void Reader::error(const std::string& ptr, const std::string& msg) {
    diag_.error(at(ptr), display(ptr) + ": " + msg);
}
void Reader::warning(const std::string& ptr, const std::string& msg) {
    diag_.warning(at(ptr), display(ptr) + ": " + msg);
}

bool Reader::is_object(const json& j, const std::string& ptr) {
    if (j.is_object()) return true;
    error(ptr, std::string("expected an object, found ") + j.type_name());
    return false;
}
bool Reader::number(const json& v, const std::string& p, double& out) {
    if (!v.is_number()) {
        error(p, std::string("expected a number, found ") + v.type_name());
        return false;
    }
    out = v.get<double>();
    if (!std::isfinite(out)) {
        error(p, "not a finite number");
        return false;
    }
    return true;
}
bool Reader::number_f(const json& v, const std::string& p, float& out) {
    double d = 0.0;
    if (!number(v, p, d)) return false;
    if (std::fabs(d) > static_cast<double>(std::numeric_limits<float>::max())) {
        error(p, "number out of range (" + v.dump() + ")");
        return false;
    }
    out = static_cast<float>(d);
    return true;
}
void Reader::get(const json& o, const std::string& p, const char* key, float& out) {
    if (const json* v = member(o, key)) number_f(*v, child(p, key), out);
}
void Reader::get(const json& o, const std::string& p, const char* key, double& out) {
    if (const json* v = member(o, key)) number(*v, child(p, key), out);
}
void Reader::get(const json& o, const std::string& p, const char* key, bool& out) {
    const json* v = member(o, key);
    if (!v) return;
    if (v->is_boolean()) out = v->get<bool>();
    else error(child(p, key), std::string("expected true or false, found ") + v->type_name());
}
void Reader::get(const json& o, const std::string& p, const char* key, std::string& out) {
    const json* v = member(o, key);
    if (!v) return;
    if (v->is_string()) out = v->get<std::string>();
    else error(child(p, key), std::string("expected a string, found ") + v->type_name());
}
const json* Reader::number_member(const json& o, const std::string& p, const char* key,
                                  std::string& kp, double& d) {
    const json* v = member(o, key);
    if (!v) return nullptr;
    kp = child(p, key);
    return number(*v, kp, d) ? v : nullptr;
}
void Reader::get_int(const json& o, const std::string& p, const char* key, int& out, int lo,
                     int hi) {
    std::string kp;
    double d = 0.0;
    const json* v = number_member(o, p, key, kp, d);
    if (!v) return;
    if (d != std::floor(d)) return error(kp, "expected an integer, found " + v->dump());
    if (d < lo || d > hi)
        return error(kp, v->dump() + " is out of range [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
    out = static_cast<int>(d);
}
void Reader::get_index(const json& o, const std::string& p, const char* key, int& out,
                       size_t count, const char* what) {
    std::string kp;
    double d = 0.0;
    const json* v = number_member(o, p, key, kp, d);
    if (!v) return;
    if (d != std::floor(d) || d < -1.0 || d >= static_cast<double>(count))
        return error(kp, "index " + v->dump() + " out of range: there " +
                             (count == 1 ? "is 1 " : "are " + std::to_string(count) + " ") +
                             what + (count == 1 ? "" : "s") + " (-1 means none)");
    out = static_cast<int>(d);
}
bool Reader::float_array(const json& o, const std::string& p, const char* key, int components,
                         std::vector<float>& out) {
    const json* v = member(o, key);
    if (!v) return true;
    std::string kp = child(p, key);
    if (!v->is_array() || v->size() % static_cast<size_t>(components) != 0) {
        error(kp, "expected a flat array of numbers, " + std::to_string(components) +
                      " per vertex");
        return false;
    }
    out.resize(v->size());
    for (size_t i = 0; i < v->size(); ++i) {
        const json& e = (*v)[i];
        double d = e.is_number() ? e.get<double>() : std::nan("");
        if (!std::isfinite(d) ||
            std::fabs(d) > static_cast<double>(std::numeric_limits<float>::max())) {
            error(kp, "element " + std::to_string(i) + " is not a finite number (" +
                          e.dump() + ")");
            return false;
        }
        out[i] = static_cast<float>(d);
    }
    return true;
}
void Reader::get_transform(const json& o, const std::string& p, const char* key, Mat4d& out) {
    const json* v = member(o, key);
    if (!v) return;
    std::string kp = child(p, key);
    if (v->is_object()) {
        Vec3d t(0.0), r(0.0), s(1.0);
        get_vec(*v, kp, "translation", t);
        get_vec(*v, kp, "rotation_deg", r);
        get_vec(*v, kp, "scale", s);
        static const char* const known[] = {"translation", "rotation_deg", "scale"};
        check_keys(*v, kp, known);
        out = compose_trs(t, r, s);
        return;
    }
    if (!v->is_array() || v->size() != 16)
        return error(kp, "expected 16 numbers (column-major) or "
                         "{translation, rotation_deg, scale}");
    Mat4d m(1.0);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            double d = 0.0;
            if (!number((*v)[static_cast<size_t>(c * 4 + r)], kp, d)) return;
            m[c][r] = d;
        }
    out = m;
}

const json* top_array(Reader& rd, const json& root, const char* key) {
    static const json kEmpty = json::array();
    const json* v = Reader::member(root, key);
    if (!v) return &kEmpty;
    if (!v->is_array()) {
        rd.error(child("", key), std::string("expected an array, found ") + v->type_name());
        return nullptr;
    }
    return v;
}

void check_medium(Reader& rd, const json& o, const std::string& p, const char* sigma_key,
                  const Vec3& sigma, const char* g_key, float g) {
    if (Reader::member(o, sigma_key) && !(std::fmin(sigma.x, std::fmin(sigma.y, sigma.z)) >= 0.0f))
        rd.error(child(p, sigma_key), "medium coefficients must be >= 0 (per unit length)");
    if (Reader::member(o, g_key) && !(std::fabs(g) < 1.0f))
        rd.error(child(p, g_key), "the phase asymmetry g must be in (-1, 1)");
}

}  // namespace ptcr::native

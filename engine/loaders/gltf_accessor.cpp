// glTF accessors: bounds-checked reads from buffer views, the spec's normalization of integer
// components, and sparse substitution. Nothing is read or allocated before the whole range has
// been checked against its buffer view and buffer, so a truncated buffer or an absurd count is
// a clear error rather than an out-of-bounds read or a huge allocation.
#include <algorithm>
#include <cstring>

#include "engine/loaders/gltf_internal.h"

namespace ptcr::gltf {

std::string json_path(const char* array, int index) {
    return std::string(array) + "[" + std::to_string(index) + "]";
}

namespace {

constexpr int kByte = TINYGLTF_COMPONENT_TYPE_BYTE;
constexpr int kUByte = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
constexpr int kShort = TINYGLTF_COMPONENT_TYPE_SHORT;
constexpr int kUShort = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
constexpr int kUInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;

/// Bytes per component of the glTF 2.0 component types; 0 for anything else (INT, DOUBLE).
size_t component_size(int type) {
    switch (type) {
        case kByte:
        case kUByte:
            return 1;
        case kShort:
        case kUShort:
            return 2;
        case kUInt:
        case kFloat:
            return 4;
        default:
            return 0;
    }
}

/// Components per element for the types an importer of geometry reads; 0 for matrices.
int type_components(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        default:
            return 0;
    }
}

template <typename T>
T load(const uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);  // glTF data is little-endian and need not be aligned
    return v;
}

template <typename T>
T decode(const uint8_t* p, int type, bool normalized);

// glTF 2.0 spec, "Animations"/"Meshes": f = max(c / 127, -1), c / 255, max(c / 32767, -1),
// c / 65535 for normalized BYTE, UNSIGNED_BYTE, SHORT, UNSIGNED_SHORT.
template <>
float decode<float>(const uint8_t* p, int type, bool normalized) {
    switch (type) {
        case kByte: {
            float v = static_cast<float>(load<int8_t>(p));
            return normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case kUByte: {
            float v = static_cast<float>(load<uint8_t>(p));
            return normalized ? v / 255.0f : v;
        }
        case kShort: {
            float v = static_cast<float>(load<int16_t>(p));
            return normalized ? std::max(v / 32767.0f, -1.0f) : v;
        }
        case kUShort: {
            float v = static_cast<float>(load<uint16_t>(p));
            return normalized ? v / 65535.0f : v;
        }
        case kUInt:
            return static_cast<float>(load<uint32_t>(p));
        default:
            return load<float>(p);
    }
}

template <>
uint32_t decode<uint32_t>(const uint8_t* p, int type, bool) {
    switch (type) {
        case kUByte:
            return load<uint8_t>(p);
        case kUShort:
            return load<uint16_t>(p);
        default:
            return load<uint32_t>(p);
    }
}

/// `count` elements of `elem_size` bytes, `stride` apart, all inside their buffer.
struct Span {
    const uint8_t* data = nullptr;
    size_t stride = 0;
};

/// Checks that bufferViews[view] lies inside its buffer and that `count` elements of
/// `elem_size` bytes at `offset` (with the view's byteStride when `strided`) lie inside the
/// view. All arithmetic is done on what is left, so no sum can overflow. On failure returns
/// nullopt and sets `*err` to a message that starts with `where`.
std::optional<Span> view_span(const tinygltf::Model& m, int view, size_t offset, size_t count,
                              size_t elem_size, bool strided, const std::string& where,
                              std::string* err) {
    if (view < 0 || static_cast<size_t>(view) >= m.bufferViews.size()) {
        *err = where + ": bufferView " + std::to_string(view) + " does not exist (the file has " +
               std::to_string(m.bufferViews.size()) + ")";
        return std::nullopt;
    }
    const tinygltf::BufferView& bv = m.bufferViews[static_cast<size_t>(view)];
    const std::string vpath = json_path("bufferViews", view);
    if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= m.buffers.size()) {
        *err = where + ": " + vpath + ".buffer " + std::to_string(bv.buffer) + " does not exist";
        return std::nullopt;
    }
    const std::vector<unsigned char>& data = m.buffers[static_cast<size_t>(bv.buffer)].data;
    if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset) {
        *err = where + ": " + vpath + " (byteOffset " + std::to_string(bv.byteOffset) +
               ", byteLength " + std::to_string(bv.byteLength) + ") extends past the end of " +
               json_path("buffers", bv.buffer) + " (" + std::to_string(data.size()) +
               " bytes): truncated buffer?";
        return std::nullopt;
    }
    const size_t stride = strided && bv.byteStride ? bv.byteStride : elem_size;
    if (stride < elem_size) {
        *err = where + ": " + vpath + ".byteStride " + std::to_string(stride) +
               " is smaller than one element (" + std::to_string(elem_size) + " bytes)";
        return std::nullopt;
    }
    const size_t len = bv.byteLength;
    if (count > 0 && (offset > len || elem_size > len - offset ||
                      count - 1 > (len - offset - elem_size) / stride)) {
        *err = where + ": " + std::to_string(count) + " elements of " + std::to_string(elem_size) +
               " bytes (stride " + std::to_string(stride) + ") at byteOffset " +
               std::to_string(offset) + " do not fit in " + vpath + " (" + std::to_string(len) +
               " bytes)";
        return std::nullopt;
    }
    return Span{data.data() + bv.byteOffset + offset, stride};
}

/// view_span, reporting failures as errors.
std::optional<Span> checked_span(Context& ctx, int view, size_t offset, size_t count,
                                 size_t elem_size, bool strided, const std::string& where) {
    std::string err;
    auto s = view_span(ctx.model, view, offset, count, elem_size, strided, where, &err);
    if (!s) ctx.error(err);
    return s;
}

/// Replaces the elements listed by a sparse accessor's indices with its values.
template <typename T>
bool apply_sparse(Context& ctx, const tinygltf::Accessor& a, int ncomp, size_t csize,
                  const std::string& where, std::vector<T>& out) {
    const auto& s = a.sparse;
    const std::string sw = where + ".sparse";
    if (s.count < 1 || static_cast<size_t>(s.count) > a.count) {
        ctx.error(sw + ": count " + std::to_string(s.count) + " must be between 1 and the " +
                  "accessor's count (" + std::to_string(a.count) + ")");
        return false;
    }
    if (s.indices.byteOffset < 0 || s.values.byteOffset < 0) {
        ctx.error(sw + ": negative byteOffset");
        return false;
    }
    const int itype = s.indices.componentType;
    if (itype != kUByte && itype != kUShort && itype != kUInt) {
        ctx.error(sw + ".indices: componentType " + std::to_string(itype) +
                  " must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
        return false;
    }
    const auto n = static_cast<size_t>(s.count);
    const size_t isize = component_size(itype);
    const size_t elem = csize * static_cast<size_t>(ncomp);
    auto ispan = checked_span(ctx, s.indices.bufferView, static_cast<size_t>(s.indices.byteOffset),
                              n, isize, false, sw + ".indices");
    if (!ispan) return false;
    auto vspan = checked_span(ctx, s.values.bufferView, static_cast<size_t>(s.values.byteOffset), n,
                              elem, false, sw + ".values");
    if (!vspan) return false;
    for (size_t k = 0; k < n; ++k) {
        uint32_t idx = decode<uint32_t>(ispan->data + k * isize, itype, false);
        if (idx >= a.count) {
            ctx.error(sw + ".indices[" + std::to_string(k) + "] = " + std::to_string(idx) +
                      " is out of range (count " + std::to_string(a.count) + ")");
            return false;
        }
        const uint8_t* p = vspan->data + k * elem;
        for (int c = 0; c < ncomp; ++c)
            out[idx * static_cast<size_t>(ncomp) + static_cast<size_t>(c)] =
                decode<T>(p + static_cast<size_t>(c) * csize, a.componentType, a.normalized);
    }
    return true;
}

/// Validates accessors[index] and decodes it to `T`; `*ncomp_out` gets the element size.
template <typename T>
std::optional<std::vector<T>> read_accessor(Context& ctx, int index, const std::string& where,
                                            bool indices, int* ncomp_out) {
    const tinygltf::Model& m = ctx.model;
    if (index < 0 || static_cast<size_t>(index) >= m.accessors.size()) {
        ctx.error(where + ": accessor " + std::to_string(index) + " does not exist (the file has " +
                  std::to_string(m.accessors.size()) + ")");
        return std::nullopt;
    }
    const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(index)];
    const std::string w = where + " (" + json_path("accessors", index) + ")";
    const int ncomp = type_components(a.type);
    const size_t csize = component_size(a.componentType);
    if (ncomp == 0 || (indices && ncomp != 1)) {
        ctx.error(w + ": type must be " + (indices ? "SCALAR" : "SCALAR or VEC2/VEC3/VEC4"));
        return std::nullopt;
    }
    if (csize == 0) {
        ctx.error(w + ": componentType " + std::to_string(a.componentType) +
                  " is not a glTF 2.0 component type");
        return std::nullopt;
    }
    if (indices && a.componentType != kUByte && a.componentType != kUShort &&
        a.componentType != kUInt) {
        ctx.error(w + ": indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
        return std::nullopt;
    }
    if (a.normalized && (a.componentType == kFloat || a.componentType == kUInt)) {
        ctx.error(w + ": normalized is only allowed for 8- and 16-bit integer components");
        return std::nullopt;
    }
    if (a.count > kMaxAccessorValues / static_cast<size_t>(ncomp)) {
        ctx.error(w + ": count " + std::to_string(a.count) + " is too large (at most " +
                  std::to_string(kMaxAccessorValues / static_cast<size_t>(ncomp)) +
                  " elements are accepted)");
        return std::nullopt;
    }
    const size_t elem = csize * static_cast<size_t>(ncomp);
    std::optional<Span> span;
    if (a.bufferView >= 0) {
        span = checked_span(ctx, a.bufferView, a.byteOffset, a.count, elem, true, w);
        if (!span) return std::nullopt;
    } else if (!a.sparse.isSparse) {
        // Allowed by the spec (all zeros), but almost always a sign of an unsupported extension.
        ctx.warning(w + ": has no bufferView; its values are all zero");
    }
    // Every range is valid: only now allocate (zeros where there is no buffer view).
    std::vector<T> out(a.count * static_cast<size_t>(ncomp), T(0));
    if (span) {
        for (size_t i = 0; i < a.count; ++i) {
            const uint8_t* p = span->data + i * span->stride;
            for (int c = 0; c < ncomp; ++c)
                out[i * static_cast<size_t>(ncomp) + static_cast<size_t>(c)] =
                    decode<T>(p + static_cast<size_t>(c) * csize, a.componentType, a.normalized);
        }
    }
    if (a.sparse.isSparse && !apply_sparse(ctx, a, ncomp, csize, w, out)) return std::nullopt;
    *ncomp_out = ncomp;
    return out;
}

}  // namespace

std::optional<FloatData> read_floats(Context& ctx, int index, const std::string& where) {
    int ncomp = 0;
    auto v = read_accessor<float>(ctx, index, where, false, &ncomp);
    if (!v) return std::nullopt;
    FloatData d;
    d.components = ncomp;
    d.count = v->size() / static_cast<size_t>(ncomp);
    d.values = std::move(*v);
    return d;
}

std::optional<std::vector<uint32_t>> read_uints(Context& ctx, int index, const std::string& where) {
    int ncomp = 0;
    return read_accessor<uint32_t>(ctx, index, where, true, &ncomp);
}

std::optional<Bytes> buffer_view_bytes(const tinygltf::Model& m, int view, const std::string& where,
                                       std::string* err) {
    if (view < 0 || static_cast<size_t>(view) >= m.bufferViews.size()) {
        *err = where + ": bufferView " + std::to_string(view) + " does not exist";
        return std::nullopt;
    }
    const size_t len = m.bufferViews[static_cast<size_t>(view)].byteLength;
    if (len == 0) {
        *err = where + ": " + json_path("bufferViews", view) + " is empty";
        return std::nullopt;
    }
    // The whole view as one element: view_span checks it against its buffer.
    auto span = view_span(m, view, 0, 1, len, false, where, err);
    if (!span) return std::nullopt;
    return Bytes{span->data, len};
}

}  // namespace ptcr::gltf

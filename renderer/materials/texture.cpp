// Texture sampling. The constructor validates every texture once and resolves it to a Baked
// record; eval then dispatches on the texel format once and runs a filter loop specialised for
// it (templates, no virtual calls, no std::function, no allocation).
#include "renderer/materials/texture.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <string>

namespace ptcr {

namespace {

/// The sRGB electro-optical transfer function (IEC 61966-2-1), encoded [0,1] to linear.
double srgb_to_linear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// floor() for any float, without the libm call the SSE2 baseline makes of std::floor. At and
/// above 2^23 every float is an integer already (and NaN or infinity pass through unchanged).
inline float fast_floor(float x) {
    if (!(std::fabs(x) < 8388608.0f)) return x;
    const float t = static_cast<float>(static_cast<int>(x));  // truncates towards zero
    return t > x ? t - 1.0f : t;
}

/// Brings a coordinate into a small range with the same wrapped result, so texel indices fit in
/// an int whatever the input: [0,1] for Repeat, [0,2] for MirroredRepeat (one mirror period),
/// [-1,2] for ClampToEdge. Non-finite coordinates become 0.
inline float reduce_coord(float u, WrapMode mode) {
    if (!std::isfinite(u)) return 0.0f;
    switch (mode) {
        case WrapMode::Repeat: return u - fast_floor(u);
        case WrapMode::MirroredRepeat: return u - 2.0f * fast_floor(u * 0.5f);
        case WrapMode::ClampToEdge: break;
    }
    return std::clamp(u, -1.0f, 2.0f);
}

/// Maps a texel index from reduce_coord's range (at most [-n-1, 2n]) into [0, n-1].
inline int wrap_index(int i, int n, WrapMode mode) {
    switch (mode) {
        case WrapMode::Repeat:
            if (i < 0) i += n;
            else if (i >= n) i -= n;
            break;
        case WrapMode::MirroredRepeat:
            if (i < 0) i = -1 - i;
            else if (i >= 2 * n) i -= 2 * n;
            if (i >= n) i = 2 * n - 1 - i;
            break;
        case WrapMode::ClampToEdge: break;
    }
    // Also the safety net for the other modes: never index outside the image.
    return std::clamp(i, 0, n - 1);
}

/// Texel readers, one per storage format and channel count: decode to linear RGBA.
template <int C>
struct FetchU8 {
    const uint8_t* px;
    int width;
    const float* rgb;    ///< decoding of colour bytes (sRGB or linear table)
    const float* alpha;  ///< decoding of alpha bytes (always the linear table)
    Vec4 operator()(int x, int y) const {
        const uint8_t* p =
            px + (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) *
                     static_cast<size_t>(C);
        if constexpr (C == 1) {
            float g = rgb[p[0]];
            return {g, g, g, 1.0f};
        } else if constexpr (C == 2) {
            float g = rgb[p[0]];
            return {g, g, g, alpha[p[1]]};
        } else if constexpr (C == 3) {
            return {rgb[p[0]], rgb[p[1]], rgb[p[2]], 1.0f};
        } else {
            return {rgb[p[0]], rgb[p[1]], rgb[p[2]], alpha[p[3]]};
        }
    }
};

template <int C>
struct FetchF32 {
    const float* px;
    int width;
    Vec4 operator()(int x, int y) const {
        const float* p =
            px + (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) *
                     static_cast<size_t>(C);
        if constexpr (C == 1) {
            return {p[0], p[0], p[0], 1.0f};
        } else if constexpr (C == 2) {
            return {p[0], p[0], p[0], p[1]};
        } else if constexpr (C == 3) {
            return {p[0], p[1], p[2], 1.0f};
        } else {
            return {p[0], p[1], p[2], p[3]};
        }
    }
};

}  // namespace

Vec2 apply_texture_transform(const TextureTransform& t, Vec2 uv) {
    Vec2 p = uv * t.scale;
    if (t.rotation != 0.0f) {
        // The spec's worked example (offset [0,1], rotation pi/2, scale 0.5 selects the lower
        // left quadrant) and the reference implementations fix this direction; see also
        // KhronosGroup/glTF issue 1563 on the GLSL listing.
        const float c = std::cos(t.rotation), s = std::sin(t.rotation);
        p = Vec2(c * p.x + s * p.y, -s * p.x + c * p.y);
    }
    return p + t.offset;
}

TextureStore::TextureStore(const CowList<Image>& images,
                           const std::vector<TextureDesc>& textures, Diagnostics& diag)
    : images_(images), textures_(textures) {
    for (int i = 0; i < 256; ++i) {
        const double v = static_cast<double>(i) / 255.0;
        linear_lut_[static_cast<size_t>(i)] = static_cast<float>(v);
        srgb_lut_[static_cast<size_t>(i)] = static_cast<float>(srgb_to_linear(v));
    }

    const size_t scene_images = images_.size();
    baked_.reserve(textures_.size());
    for (size_t ti = 0; ti < textures_.size(); ++ti) {
        const TextureDesc& t = textures_[ti];
        Baked b;
        b.wrap_s = t.wrap_s;
        b.wrap_t = t.wrap_t;
        b.filter = t.filter;
        if (t.kind == TextureDesc::Kind::Checker) {
            b.format = Baked::Format::Checker;
            b.checker_a = t.checker_a;
            b.checker_b = t.checker_b;
            b.checker_scale = t.checker_scale;
            baked_.push_back(b);
            continue;
        }

        // Anything eval would index out of bounds with is refused here, once.
        std::string problem;
        const bool in_range = t.image >= 0 && static_cast<size_t>(t.image) < scene_images;
        if (!in_range) {
            problem = t.image < 0 ? "no image" : "image index " + std::to_string(t.image) +
                                                     " out of range";
        } else {
            const Image& img = std::as_const(images_)[static_cast<size_t>(t.image)];
            const bool dims_ok = img.width > 0 && img.height > 0 && img.channels >= 1 &&
                                 img.channels <= 4 &&
                                 int64_t(img.width) <= kMaxImagePixels / int64_t(img.height);
            const size_t want = dims_ok ? static_cast<size_t>(img.width) *
                                              static_cast<size_t>(img.height) *
                                              static_cast<size_t>(img.channels)
                                        : 0;
            if (!dims_ok)
                problem = "image '" + img.name + "' is empty or has a bad size";
            else if (img.is_float() ? img.f32.size() != want : img.u8.size() != want)
                problem = "image '" + img.name + "' has the wrong amount of pixel data";
        }

        int image_index = t.image;
        if (!problem.empty()) {
            std::string label = !t.name.empty() ? t.name
                                : in_range ? std::as_const(images_)[static_cast<size_t>(t.image)].name
                                           : std::string();
            std::string what = !t.name.empty() ? "texture '" + t.name + "'"
                                               : "texture " + std::to_string(ti);
            diag.warning({label, 0}, what + " (" + problem +
                                         "): missing or unreadable image, using a magenta "
                                         "placeholder");
            image_index = static_cast<int>(images_.size());
            images_.push_back(make_missing_texture_image(label.empty() ? what : label));
        }
        const Image& img = std::as_const(images_)[static_cast<size_t>(image_index)];
        b.format = img.is_float() ? Baked::Format::F32 : Baked::Format::U8;
        b.image = image_index;
        b.width = img.width;
        b.height = img.height;
        b.channels = img.channels;
        b.fwidth = static_cast<float>(img.width);
        b.fheight = static_cast<float>(img.height);
        baked_.push_back(b);
    }
}

namespace {

/// Nearest or bilinear filtering of decoded texels; `fetch(x, y)` reads one wrapped texel.
template <class Fetch>
inline Vec4 filter_texels(int width, int height, float fwidth, float fheight, WrapMode ws,
                          WrapMode wt, FilterMode filter, Vec2 uv, const Fetch& fetch) {
    const float u = reduce_coord(uv.x, ws), v = reduce_coord(uv.y, wt);
    if (filter == FilterMode::Nearest) {
        const int x = wrap_index(static_cast<int>(fast_floor(u * fwidth)), width, ws);
        const int y = wrap_index(static_cast<int>(fast_floor(v * fheight)), height, wt);
        return fetch(x, y);
    }
    // Texel centres sit at (i + 0.5) / size: shift by half a texel to find the 2x2 footprint.
    const float x = u * fwidth - 0.5f, y = v * fheight - 0.5f;
    const float fx = fast_floor(x), fy = fast_floor(y);
    const float tx = x - fx, ty = y - fy;
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const int x0 = wrap_index(ix, width, ws), x1 = wrap_index(ix + 1, width, ws);
    const int y0 = wrap_index(iy, height, wt), y1 = wrap_index(iy + 1, height, wt);
    const Vec4 top = fetch(x0, y0) * (1.0f - tx) + fetch(x1, y0) * tx;
    const Vec4 bottom = fetch(x0, y1) * (1.0f - tx) + fetch(x1, y1) * tx;
    return top * (1.0f - ty) + bottom * ty;
}

/// 0 or 1: the parity of an integer-valued float (exact below 2^24, defined beyond).
inline float parity(float k) { return k - 2.0f * fast_floor(k * 0.5f); }

}  // namespace

Vec4 TextureStore::eval(TextureId id, Vec2 uv, bool srgb) const {
    if (id < 0 || static_cast<size_t>(id) >= baked_.size()) return Vec4(1.0f);
    const Baked& b = baked_[static_cast<size_t>(id)];

    if (b.format == Baked::Format::Checker) {
        // Square (0,0), [0, 1/scale)^2, has colour a; neighbours alternate.
        float su = uv.x * b.checker_scale, sv = uv.y * b.checker_scale;
        if (!std::isfinite(su)) su = 0.0f;
        if (!std::isfinite(sv)) sv = 0.0f;
        const bool odd = (parity(fast_floor(su)) != parity(fast_floor(sv)));
        return Vec4(odd ? b.checker_b : b.checker_a, 1.0f);
    }

    const Image& img = images_[static_cast<size_t>(b.image)];
    auto run = [&](const auto& fetch) {
        return filter_texels(b.width, b.height, b.fwidth, b.fheight, b.wrap_s, b.wrap_t,
                             b.filter, uv, fetch);
    };
    if (b.format == Baked::Format::F32) {
        const float* px = img.f32.data();
        switch (b.channels) {
            case 1: return run(FetchF32<1>{px, b.width});
            case 2: return run(FetchF32<2>{px, b.width});
            case 3: return run(FetchF32<3>{px, b.width});
            default: return run(FetchF32<4>{px, b.width});
        }
    }
    const uint8_t* px = img.u8.data();
    const float* rgb = srgb ? srgb_lut_.data() : linear_lut_.data();
    const float* alpha = linear_lut_.data();
    switch (b.channels) {
        case 1: return run(FetchU8<1>{px, b.width, rgb, alpha});
        case 2: return run(FetchU8<2>{px, b.width, rgb, alpha});
        case 3: return run(FetchU8<3>{px, b.width, rgb, alpha});
        default: return run(FetchU8<4>{px, b.width, rgb, alpha});
    }
}

Vec4 TextureStore::eval(const TextureSlot& slot, const Vec2 uv_sets[2], bool srgb) const {
    if (!slot.present()) return Vec4(1.0f);
    Vec2 uv = apply_texture_transform(slot.transform, uv_sets[slot.texcoord == 1 ? 1 : 0]);
    return eval(slot.texture, uv, srgb);
}

BakedTextures bake_textures(const SceneDesc& desc, const BakedTextures* reuse) {
    BakedTextures t;
    for (size_t i = 0; i < desc.images.size(); ++i) t.images.push_back(desc.images.shared(i));
    if (reuse && reuse->images == t.images && reuse->descs == desc.textures) {
        t.store = reuse->store;
        t.diag = reuse->diag;
    } else {
        t.store = std::make_shared<const TextureStore>(desc.images, desc.textures, t.diag);
    }
    t.descs = desc.textures;
    return t;
}

}  // namespace ptcr

// Image loading: stb_image for the 8-bit formats and Radiance HDR, tinyexr for OpenEXR, and a
// reader of our own for PFM. Every path reads the header first and refuses absurd sizes before
// anything is allocated.
#include "engine/image.h"

#include <stb_image.h>
#include <tinyexr.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>

namespace ptcr {

namespace {

ImageLoadResult fail(const std::string& name, const std::string& what) {
    return {std::nullopt, name + ": " + what};
}

/// "" when the size is acceptable, otherwise why not.
std::string check_dimensions(int64_t w, int64_t h) {
    if (w <= 0 || h <= 0)
        return "invalid image size " + std::to_string(w) + " x " + std::to_string(h);
    if (w > kMaxImagePixels / h)
        return "image is " + std::to_string(w) + " x " + std::to_string(h) +
               " pixels, more than the limit of " + std::to_string(kMaxImagePixels) + " pixels";
    return {};
}

/// The format a file claims by its first bytes, for messages ("" when there is no magic number,
/// as with TGA). stb_image itself only ever says "unknown image type" when its header probe fails.
std::string sniff_format(const uint8_t* data, size_t size) {
    auto starts = [&](const char* magic, size_t n) {
        return size >= n && std::memcmp(data, magic, n) == 0;
    };
    if (starts("\x89PNG\r\n\x1a\n", 8)) return "PNG";
    if (starts("\xff\xd8\xff", 3)) return "JPEG";
    if (starts("GIF87a", 6) || starts("GIF89a", 6)) return "GIF";
    if (starts("BM", 2)) return "BMP";
    if (starts("#?RADIANCE", 10) || starts("#?RGBE", 6)) return "HDR";
    if (starts("8BPS", 4)) return "PSD";
    return {};
}

uint32_t be32(const uint8_t* p) {
    return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3];
}

/// Whether a PNG's chunk sequence ends before its IEND chunk does (a cut-off download).
bool png_is_truncated(const uint8_t* data, size_t size) {
    size_t at = 8;
    while (at + 8 <= size) {
        const uint64_t len = be32(data + at);
        if (std::memcmp(data + at + 4, "IEND", 4) == 0) return false;
        at += 12 + len;  // length, type, data, CRC
    }
    return true;
}

/// Why stb_image could not decode data whose header it read. Its own reason is appended when it
/// says something (short ones are fragments of chunk names from its static buffers).
std::string decode_failure(const std::string& format, const uint8_t* data, size_t size) {
    if (format == "PNG" && png_is_truncated(data, size)) return "truncated PNG";
    std::string s = "truncated or corrupt " + (format.empty() ? std::string("image data") : format);
    const char* r = stbi_failure_reason();
    if (r && std::strlen(r) > 4) s += std::string(": ") + r;
    return s;
}

bool is_exr(const uint8_t* data, size_t size) {
    static constexpr uint8_t kMagic[4] = {0x76, 0x2f, 0x31, 0x01};
    return size >= 4 && std::memcmp(data, kMagic, 4) == 0;
}

/// tinyexr error text, freed.
std::string exr_reason(const char* msg, const char* fallback) {
    std::string s = msg ? msg : fallback;
    if (msg) FreeEXRErrorMessage(msg);
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
}

// tinyexr's header and image, freed on every path (its LoadEXRFromMemory leaks the header when
// the pixel data is bad, which the sanitizer runs found).
struct ExrOwned {
    EXRHeader header;
    EXRImage image;
    bool header_parsed = false, image_loaded = false;
    ExrOwned() {
        InitEXRHeader(&header);
        InitEXRImage(&image);
    }
    ~ExrOwned() {
        if (image_loaded) FreeEXRImage(&image);
        if (header_parsed) FreeEXRHeader(&header);
    }
    ExrOwned(const ExrOwned&) = delete;
    ExrOwned& operator=(const ExrOwned&) = delete;
};

// Checks that every chunk of the pixel data lies inside the file before tinyexr decodes it:
// tinyexr 1.0.1 leaks the channel buffers it allocated when a chunk is cut off (truncated
// files). Returns "" when complete (or when the layout is one this check does not know, left to
// tinyexr), else the reason.
std::string check_exr_chunks(const EXRHeader& header, const uint8_t* data, size_t size, int64_t w, int64_t h) {
    int64_t chunks = 0;
    size_t chunk_header = 8;  // scanline: y, data size
    if (header.tiled) {
        if (header.tile_level_mode != TINYEXR_TILE_ONE_LEVEL || header.tile_size_x <= 0 || header.tile_size_y <= 0)
            return "";
        chunks = ((w + header.tile_size_x - 1) / header.tile_size_x) * ((h + header.tile_size_y - 1) / header.tile_size_y);
        chunk_header = 20;  // tile x, y, level x, y, data size
    } else {
        int lines = 0;
        switch (header.compression_type) {
            case TINYEXR_COMPRESSIONTYPE_NONE:
            case TINYEXR_COMPRESSIONTYPE_RLE:
            case TINYEXR_COMPRESSIONTYPE_ZIPS: lines = 1; break;
            case TINYEXR_COMPRESSIONTYPE_ZIP: lines = 16; break;
            case TINYEXR_COMPRESSIONTYPE_PIZ: lines = 32; break;
            default: return "";
        }
        chunks = (h + lines - 1) / lines;
    }
    const size_t table = 8 + size_t(header.header_len);
    if (chunks <= 0 || table + 8 * size_t(chunks) > size) return "truncated offset table";
    for (int64_t i = 0; i < chunks; ++i) {
        uint64_t off = 0;
        std::memcpy(&off, data + table + 8 * size_t(i), 8);  // little-endian, as EXR is
        if (off > size || size - off < chunk_header) return "truncated pixel data";
        int32_t len = 0;
        std::memcpy(&len, data + off + chunk_header - 4, 4);
        if (len < 0 || size - off - chunk_header < size_t(len)) return "truncated pixel data";
    }
    return "";
}

ImageLoadResult load_exr(const uint8_t* data, size_t size, const std::string& name) {
    EXRVersion version;
    if (ParseEXRVersionFromMemory(&version, data, size) != TINYEXR_SUCCESS)
        return fail(name, "cannot decode image (EXR: bad or truncated version header)");
    if (version.multipart || version.non_image)
        return fail(name,
                    "cannot decode image (EXR: multi-part and deep images are not supported)");

    // The header alone first: its data window gives the size before any pixel memory.
    ExrOwned exr;
    EXRHeader& header = exr.header;
    const char* msg = nullptr;
    const int hrc = ParseEXRHeaderFromMemory(&header, &version, data, size, &msg);
    exr.header_parsed = true;  // FreeEXRHeader is safe on a partly filled header
    if (hrc != TINYEXR_SUCCESS)
        return fail(name, "cannot decode image (EXR: " + exr_reason(msg, "bad header") + ")");
    const int64_t w = int64_t(header.data_window.max_x) - header.data_window.min_x + 1;
    const int64_t h = int64_t(header.data_window.max_y) - header.data_window.min_y + 1;
    if (std::string bad = check_dimensions(w, h); !bad.empty()) return fail(name, bad);
    int idx[4] = {-1, -1, -1, -1};  // R, G, B, A
    for (int c = 0; c < header.num_channels; ++c) {
        static const char* const kNames[4] = {"R", "G", "B", "A"};
        for (int k = 0; k < 4; ++k)
            if (std::strcmp(header.channels[c].name, kNames[k]) == 0) idx[k] = c;
        if (header.pixel_types[c] == TINYEXR_PIXELTYPE_HALF) header.requested_pixel_types[c] = TINYEXR_PIXELTYPE_FLOAT;
    }
    // One channel is grey, whatever its name; otherwise R, G and B are needed.
    const bool grey = header.num_channels == 1;
    if (!grey && (idx[0] < 0 || idx[1] < 0 || idx[2] < 0))
        return fail(name, "cannot decode image (EXR: no R, G and B channels)");
    for (int c = 0; c < header.num_channels; ++c)
        if (header.pixel_types[c] == TINYEXR_PIXELTYPE_UINT)
            return fail(name, "cannot decode image (EXR: integer channels are not supported)");
    const int channels = grey ? 1 : idx[3] >= 0 ? 4 : 3;
    if (std::string bad = check_exr_chunks(header, data, size, w, h); !bad.empty())
        return fail(name, "cannot decode image (EXR: " + bad + ")");

    msg = nullptr;
    const int irc = LoadEXRImageFromMemory(&exr.image, &header, data, size, &msg);
    // On failure tinyexr has already freed the image's pixels (without clearing the pointers):
    // freeing them again would be a double free.
    exr.image_loaded = irc == TINYEXR_SUCCESS;
    if (irc != TINYEXR_SUCCESS)
        return fail(name, "cannot decode image (EXR: " + exr_reason(msg, "unreadable pixel data") + ")");
    const EXRImage& im = exr.image;
    if (int64_t(im.width) != w || int64_t(im.height) != h)
        return fail(name, "cannot decode image (EXR: decoded size does not match its header)");

    Image img;
    img.name = name;
    img.width = im.width;
    img.height = im.height;
    img.channels = channels;
    const size_t n = static_cast<size_t>(im.width) * static_cast<size_t>(im.height);
    img.f32.assign(n * static_cast<size_t>(channels), 0.0f);
    const int src_ch[4] = {grey ? 0 : idx[0], grey ? 0 : idx[1], grey ? 0 : idx[2], idx[3]};
    // Copies a block of `bw` x `bh` floats per channel (`planes`) to the image at (x0, y0).
    auto copy_block = [&](unsigned char* const* planes, int x0, int y0, int bw, int bh) -> bool {
        if (!planes) return false;
        for (int c = 0; c < channels; ++c)
            if (!planes[src_ch[c]]) return false;
        for (int j = 0; j < bh; ++j)
            for (int i = 0; i < bw; ++i) {
                const int x = x0 + i, y = y0 + j;
                if (x < 0 || y < 0 || x >= im.width || y >= im.height) continue;
                const size_t dst = (static_cast<size_t>(y) * static_cast<size_t>(im.width) + static_cast<size_t>(x)) *
                                   static_cast<size_t>(channels);
                const size_t src = static_cast<size_t>(j) * static_cast<size_t>(bw) + static_cast<size_t>(i);
                for (int c = 0; c < channels; ++c)
                    img.f32[dst + static_cast<size_t>(c)] = reinterpret_cast<const float*>(planes[src_ch[c]])[src];
            }
        return true;
    };
    bool ok = true;
    if (header.tiled) {
        if (!im.tiles || header.tile_size_x <= 0 || header.tile_size_y <= 0) ok = false;
        for (int t = 0; ok && t < im.num_tiles; ++t) {
            const EXRTile& tile = im.tiles[t];
            ok = copy_block(tile.images, tile.offset_x * header.tile_size_x, tile.offset_y * header.tile_size_y,
                            tile.width, tile.height);
        }
    } else {
        ok = copy_block(im.images, 0, 0, im.width, im.height);
    }
    if (!ok) return fail(name, "cannot decode image (EXR: missing pixel data)");
    return {std::move(img), {}};
}

/// stb_image's Radiance reader loops forever on a zero-length run, which is what it reads at the
/// end of truncated data (its byte reader returns 0 there), and silently zero-fills short flat
/// data. Walk the pixel stream the same way it will, without decoding, and refuse both first.
/// Returns "" when the stream is complete, otherwise the reason.
std::string check_hdr_stream(const uint8_t* data, size_t size, int64_t width, int64_t height) {
    const uint8_t* p = data;
    const uint8_t* const end = data + size;
    auto get8 = [&]() -> int { return p < end ? *p++ : 0; };
    // Header lines exactly as stb_image tokenises them: identifier, variables up to an empty
    // line, then the resolution line. Pixel data starts after it.
    auto skip_token = [&]() -> size_t {
        size_t len = 0;
        int c = get8();
        while (p < end && c != '\n') {
            if (++len == 1023) {
                while (p < end && get8() != '\n') {
                }
                break;
            }
            c = get8();
        }
        return len;
    };
    skip_token();
    while (skip_token() != 0) {
    }
    skip_token();

    const auto remaining = [&]() { return static_cast<int64_t>(end - p); };
    const int64_t flat_bytes = width * height * 4;
    if (width < 8 || width >= 32768)  // stb_image reads these unencoded
        return remaining() < flat_bytes ? "truncated HDR pixel data" : "";
    for (int64_t y = 0; y < height; ++y) {
        if (remaining() < 4) return "truncated HDR pixel data";
        if (p[0] != 2 || p[1] != 2 || (p[2] & 0x80)) {
            // Not run-length encoded: stb_image reads the whole image flat from here.
            return remaining() < flat_bytes ? "truncated HDR pixel data" : "";
        }
        if (((int64_t(p[2]) << 8) | p[3]) != width) return "corrupt HDR scanline length";
        p += 4;
        for (int channel = 0; channel < 4; ++channel) {
            for (int64_t x = 0; x < width;) {
                if (p >= end) return "truncated HDR pixel data";
                int count = *p++;
                if (count > 128) {  // a run of one value
                    if (p >= end) return "truncated HDR pixel data";
                    ++p;
                    count -= 128;
                } else {  // literal bytes
                    if (count == 0) return "corrupt HDR run-length data (empty run)";
                    if (remaining() < count) return "truncated HDR pixel data";
                    p += count;
                }
                if (count > width - x) return "corrupt HDR run-length data";
                x += count;
            }
        }
    }
    return {};
}

bool is_pfm(const uint8_t* data, size_t size) {
    return size >= 3 && data[0] == 'P' && (data[1] == 'F' || data[1] == 'f') &&
           (data[2] == '\n' || data[2] == ' ' || data[2] == '\r' || data[2] == '\t');
}

/// PFM: "PF" (RGB) or "Pf" (grey), width, height, a scale whose sign gives the byte order
/// (negative: little-endian), one whitespace byte, then rows bottom first.
ImageLoadResult load_pfm(const uint8_t* data, size_t size, const std::string& name) {
    size_t at = 2;
    auto token = [&]() -> std::string {
        while (at < size && std::isspace(data[at])) ++at;
        std::string t;
        while (at < size && !std::isspace(data[at]) && t.size() < 32) t += static_cast<char>(data[at++]);
        return t;
    };
    const std::string ws = token(), hs = token(), ss = token();
    char* end = nullptr;
    const long long w = std::strtoll(ws.c_str(), &end, 10);
    const bool w_ok = !ws.empty() && *end == '\0';
    const long long h = std::strtoll(hs.c_str(), &end, 10);
    const bool h_ok = !hs.empty() && *end == '\0';
    const double scale = std::strtod(ss.c_str(), &end);
    if (!w_ok || !h_ok || ss.empty() || *end != '\0' || !(scale == scale) || at >= size)
        return fail(name, "cannot decode image (PFM: bad header)");
    if (std::string why = check_dimensions(w, h); !why.empty()) return fail(name, why);
    ++at;  // the single whitespace byte after the scale
    const int comps = data[1] == 'F' ? 3 : 1;
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h) * static_cast<size_t>(comps);
    if (size - at < n * sizeof(float)) return fail(name, "cannot decode image (PFM: truncated pixel data)");
    Image img;
    img.name = name;
    img.width = static_cast<int>(w);
    img.height = static_cast<int>(h);
    img.channels = comps;
    img.f32.resize(n);
    const bool file_le = scale < 0;
    const size_t row = static_cast<size_t>(w) * static_cast<size_t>(comps);
    for (size_t y = 0; y < static_cast<size_t>(h); ++y) {
        // Rows are stored bottom first.
        std::memcpy(&img.f32[(static_cast<size_t>(h) - 1 - y) * row], data + at + y * row * sizeof(float),
                    row * sizeof(float));
    }
    if (file_le != (std::endian::native == std::endian::little))
        for (float& v : img.f32) v = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<uint32_t>(v)));
    return {std::move(img), {}};
}

ImageLoadResult load_stb(const uint8_t* data, size_t size, const std::string& name) {
    const int len = static_cast<int>(size);  // the caller checked size <= INT_MAX
    const std::string format = sniff_format(data, size);
    // stb_image's PNG probe rejects sizes it finds too large only with "unknown image type":
    // read the IHDR size directly so such a file is refused with its real dimensions.
    if (format == "PNG" && size >= 24 && std::memcmp(data + 12, "IHDR", 4) == 0) {
        if (std::string bad = check_dimensions(be32(data + 16), be32(data + 20)); !bad.empty())
            return fail(name, bad);
    }
    int w = 0, h = 0, comp = 0;
    if (!stbi_info_from_memory(data, len, &w, &h, &comp)) {
        if (format.empty())
            return fail(name, "cannot decode image (unrecognised format; expected PNG, JPEG, "
                              "BMP, TGA, GIF, HDR or EXR)");
        if (format == "PNG" && png_is_truncated(data, size))
            return fail(name, "cannot decode image (truncated PNG)");
        return fail(name, "cannot decode image (truncated or corrupt " + format + " header)");
    }
    if (std::string bad = check_dimensions(w, h); !bad.empty()) return fail(name, bad);

    Image img;
    img.name = name;
    if (stbi_is_hdr_from_memory(data, len)) {
        if (std::string bad = check_hdr_stream(data, size, w, h); !bad.empty())
            return fail(name, "cannot decode image (" + bad + ")");
        int iw = 0, ih = 0, ic = 0;
        float* px = stbi_loadf_from_memory(data, len, &iw, &ih, &ic, 0);
        if (!px)
            return fail(name, "cannot decode image (" + decode_failure("HDR", data, size) + ")");
        std::unique_ptr<float, decltype(&stbi_image_free)> owner(px, &stbi_image_free);
        if (iw != w || ih != h || ic < 1 || ic > 4)
            return fail(name, "cannot decode image (decoded size does not match its header)");
        img.width = iw;
        img.height = ih;
        img.channels = ic;
        img.f32.assign(px, px + static_cast<size_t>(iw) * static_cast<size_t>(ih) *
                                    static_cast<size_t>(ic));
    } else {
        // 16-bit PNGs come back reduced to 8 bits: stb_image's default for this call.
        int iw = 0, ih = 0, ic = 0;
        uint8_t* px = stbi_load_from_memory(data, len, &iw, &ih, &ic, 0);
        if (!px)
            return fail(name, "cannot decode image (" + decode_failure(format, data, size) + ")");
        std::unique_ptr<uint8_t, decltype(&stbi_image_free)> owner(px, &stbi_image_free);
        if (iw != w || ih != h || ic < 1 || ic > 4)
            return fail(name, "cannot decode image (decoded size does not match its header)");
        img.width = iw;
        img.height = ih;
        img.channels = ic;
        img.u8.assign(px, px + static_cast<size_t>(iw) * static_cast<size_t>(ih) *
                                   static_cast<size_t>(ic));
    }
    return {std::move(img), {}};
}

}  // namespace

ImageLoadResult load_image_file(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
    std::unique_ptr<std::FILE, decltype(&std::fclose)> owner(f, &std::fclose);
    try {
        // Read in chunks rather than trusting a size from the file system (pipes, /proc),
        // but stop as soon as the file is bigger than any decoder accepts.
        std::vector<uint8_t> bytes;
        uint8_t chunk[1 << 16];
        for (;;) {
            size_t got = std::fread(chunk, 1, sizeof(chunk), f);
            if (got > 0) {
                if (bytes.size() + got > static_cast<size_t>(INT_MAX))
                    return fail(path, "cannot read (file larger than 2 GiB)");
                bytes.insert(bytes.end(), chunk, chunk + got);
            }
            if (got < sizeof(chunk)) break;
        }
        if (std::ferror(f))
            return fail(path, std::string("cannot read (") + std::strerror(errno) + ")");
        return load_image_memory(bytes.data(), bytes.size(), path);
    } catch (const std::exception& e) {
        return fail(path, std::string("cannot read (") + e.what() + ")");
    }
}

ImageLoadResult load_image_memory(const uint8_t* data, size_t size, const std::string& name) {
    if (!data || size == 0) return fail(name, "cannot decode image (no data)");
    if (size > static_cast<size_t>(INT_MAX))
        return fail(name, "cannot decode image (more than 2 GiB of data)");
    try {
        if (is_exr(data, size)) return load_exr(data, size, name);
        if (is_pfm(data, size)) return load_pfm(data, size, name);
        return load_stb(data, size, name);
    } catch (const std::exception& e) {  // std::bad_alloc from the copies: never throw
        return fail(name, std::string("cannot decode image (") + e.what() + ")");
    }
}

ImageLoadResult load_image_rgb(const std::string& path) {
    ImageLoadResult r = load_image_file(path);
    if (r.image) r.image = to_rgb_float(*r.image);
    return r;
}

Image Image::rgb(int width, int height, std::vector<float> rgb) {
    Image img;
    img.width = width;
    img.height = height;
    img.channels = 3;
    if (rgb.empty()) rgb.assign(static_cast<size_t>(std::max(0, width)) * static_cast<size_t>(std::max(0, height)) * 3, 0.0f);
    img.f32 = std::move(rgb);
    return img;
}

Image to_rgb_float(const Image& img) {
    Image out = Image::rgb(img.width, img.height);
    out.name = img.name;
    const size_t n = static_cast<size_t>(img.width) * static_cast<size_t>(img.height);
    const int c = img.channels;
    if (c <= 0) return out;
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            const size_t src = i * static_cast<size_t>(c) + static_cast<size_t>(c >= 3 ? k : 0);
            out.f32[3 * i + static_cast<size_t>(k)] = img.is_float() ? img.f32[src] : static_cast<float>(img.u8[src]) / 255.0f;
        }
    return out;
}

Image make_missing_texture_image(const std::string& name) {
    Image img;
    img.name = name;
    img.width = img.height = 8;
    img.channels = 4;
    img.u8.resize(8 * 8 * 4);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            bool m = ((x / 2) + (y / 2)) % 2 == 0;
            uint8_t* p = &img.u8[static_cast<size_t>(4 * (y * 8 + x))];
            p[0] = m ? 255 : 0; p[1] = 0; p[2] = m ? 255 : 0; p[3] = 255;
        }
    return img;
}

}  // namespace ptcr

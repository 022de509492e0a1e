// PTCR 2.0 `.scn` import (engine/loaders/scn_loader.h): the file's lines go through the
// tokenizer (engine/loaders/scn_tokenizer.h) and then the translator
// (engine/loaders/scn_translator.h). Unlike PTCR 2.0, every line that does not match its
// section's grammar is reported with its line number. This file also reads `.msh` meshes.
#include "engine/loaders/scn_loader.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include "engine/loaders/scn_tokenizer.h"
#include "engine/loaders/scn_translator.h"

namespace ptcr {

namespace {

namespace fs = std::filesystem;

/// Refuse text files above this size (a .scn is a few kilobytes; this guards absurd inputs).
constexpr std::uintmax_t kMaxScnBytes = std::uintmax_t(64) << 20;

bool read_u32(std::istream& in, uint32_t& v) {
    unsigned char b[4];
    if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
    v = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    return true;
}

/// Checks a `.msh` header's counts against the file's `size`; reports and returns false on a
/// problem. A few bytes too many are only warned about.
bool check_msh_counts(uint32_t nv, uint32_t nf, std::uintmax_t size, const FileLoc& loc,
                      Diagnostics& diag) {
    if (nv > kMaxMshCount || nf > kMaxMshCount) {
        diag.error(loc, "absurd .msh counts (" + std::to_string(nv) + " vertices, " +
                            std::to_string(nf) + " faces; the limit is " +
                            std::to_string(kMaxMshCount) + ")");
        return false;
    }
    const uint64_t need = 8 + 12 * uint64_t(nv) + 12 * uint64_t(nf);
    if (size < need) {
        diag.error(loc, "truncated .msh: " + std::to_string(nv) + " vertices and " +
                            std::to_string(nf) + " faces need " + std::to_string(need) +
                            " bytes, the file has " + std::to_string(size));
        return false;
    }
    if (nv == 0 || nf == 0) {
        diag.error(loc, "empty .msh (" + std::to_string(nv) + " vertices, " + std::to_string(nf) +
                            " faces)");
        return false;
    }
    if (size > need)
        diag.warning(loc,
                     std::to_string(size - need) + " trailing bytes after the .msh data ignored");
    return true;
}

/// Reads m.positions.size() vertices of three float32 each; they must be finite.
bool read_msh_vertices(std::istream& in, MeshDesc& m, const FileLoc& loc, Diagnostics& diag) {
    for (size_t i = 0; i < m.positions.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            uint32_t bits = 0;
            if (!read_u32(in, bits)) {
                diag.error(loc, "read error in the .msh vertices");
                return false;
            }
            float f = 0.0f;
            std::memcpy(&f, &bits, sizeof f);
            if (!std::isfinite(f)) {
                diag.error(loc, "vertex " + std::to_string(i) + " is not finite");
                return false;
            }
            m.positions[i][c] = f;
        }
    }
    return true;
}

/// Reads m.indices.size() vertex indices; each must be below `nv`.
bool read_msh_faces(std::istream& in, uint32_t nv, MeshDesc& m, const FileLoc& loc,
                    Diagnostics& diag) {
    for (size_t i = 0; i < m.indices.size(); ++i) {
        if (!read_u32(in, m.indices[i])) {
            diag.error(loc, "read error in the .msh faces");
            return false;
        }
        if (m.indices[i] >= nv) {
            diag.error(loc, "face " + std::to_string(i / 3) + " has vertex index " +
                                std::to_string(m.indices[i]) + " (only " + std::to_string(nv) +
                                " vertices)");
            return false;
        }
    }
    return true;
}

}  // namespace

namespace scn {

void set_smooth_normals(MeshDesc& m) {
    std::vector<Vec3> n(m.positions.size(), Vec3(0.0f));
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
        Vec3 f = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
        n[a] += f, n[b] += f, n[c] += f;
    }
    for (Vec3& v : n) {
        float l = glm::length(v);
        v = l > 0.0f ? v / l : Vec3(0, 1, 0);
    }
    m.normals = std::move(n);
    m.tangents.clear();
}

Translator::Translator(std::string path, Diagnostics& diag) : path_(std::move(path)), diag_(diag) {
    dir_ = fs::path(path_).parent_path();
    scene_.name = fs::path(path_).stem().string();
}

/// Sections in file order (objects, materials, params), so the diagnostics come in the order
/// of the lines they name, then what is resolved at the end.
std::optional<SceneDesc> Translator::run(const Tokens& tokens) {
    if (tokens.section_lines == 0) {
        diag_.error({path_, 0},
                    "no '*' section line: not a PTCR 2.0 .scn file (expected *Objects, "
                    "*Materials, *Params)");
        return std::nullopt;
    }
    for (const ObjectStatement& st : tokens.objects) object(st);
    for (const MaterialStatement& st : tokens.materials) material(st);
    for (const ParamStatement& st : tokens.params) param(st);
    for (const FileLoc& loc : tokens.extra_sections)
        diag_.warning(loc, "more than three '*' sections: lines after this one are ignored");
    // What finish() reports without a line of its own points at the file's last line.
    here_ = {path_, tokens.line_count};
    finish();
    return std::move(scene_);
}

}  // namespace scn

std::optional<MeshDesc> load_msh(const std::string& path, Diagnostics& diag) {
    const FileLoc loc{path, 0};
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        diag.error(loc, "cannot open the .msh file");
        return std::nullopt;
    }
    std::error_code ec;
    std::uintmax_t size = fs::file_size(path, ec);
    if (ec) {
        diag.error(loc, "cannot read the .msh file size");
        return std::nullopt;
    }
    uint32_t nv = 0, nf = 0;
    if (size < 8 || !read_u32(in, nv) || !read_u32(in, nf)) {
        diag.error(loc, "truncated .msh header (" + std::to_string(size) + " bytes; needs 8)");
        return std::nullopt;
    }
    if (!check_msh_counts(nv, nf, size, loc, diag)) return std::nullopt;
    MeshDesc m;
    m.name = fs::path(path).stem().string();
    m.positions.resize(nv);
    if (!read_msh_vertices(in, m, loc, diag)) return std::nullopt;
    m.indices.resize(3 * size_t(nf));
    if (!read_msh_faces(in, nv, m, loc, diag)) return std::nullopt;
    scn::set_smooth_normals(m);
    return m;
}

LoadResult load_scn(const std::string& path) {
    LoadResult r;
    const FileLoc loc{path, 0};
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        r.diagnostics.error(loc, fs::exists(path, ec) ? "not a regular file" : "no such file");
        return r;
    }
    std::uintmax_t size = fs::file_size(path, ec);
    if (ec) {
        r.diagnostics.error(loc, "cannot read the file size");
        return r;
    }
    if (size == 0) {
        r.diagnostics.error(loc,
                            "empty file: a .scn has *Objects, *Materials and *Params sections");
        return r;
    }
    if (size > kMaxScnBytes) {
        r.diagnostics.error(loc, "file too large for a .scn (" + std::to_string(size) + " bytes)");
        return r;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        r.diagnostics.error(loc, "cannot open the file");
        return r;
    }
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(std::move(l));
    scn::Translator translator(path, r.diagnostics);
    r.scene = translator.run(scn::tokenize(path, lines));
    return r;
}

}  // namespace ptcr

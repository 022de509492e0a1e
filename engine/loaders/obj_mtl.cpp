// MTL files for the OBJ importer: read by our own reader so that each material knows its file
// (texture paths are relative to it) and which statements it really had (tinyobjloader fills
// defaults that cannot be told from given values). See engine/loaders/obj_internal.h.
#include <algorithm>
#include <istream>
#include <sstream>
#include <system_error>

#include "engine/loaders/obj_internal.h"
#include "engine/loaders/text_util.h"

namespace ptcr::obj {

namespace fs = std::filesystem;
using text::for_each_line;
using text::is_blank;
using text::locate_file;
using text::read_whole_file;
using text::skip_blanks;
using text::trimmed;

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

MtlReader::MtlReader(std::string obj_path, const std::vector<MtllibStatement>& mtllibs)
    : obj_path_(std::move(obj_path)), mtllibs_(mtllibs) {
    obj_dir_ = fs::path(obj_path_).parent_path();
}

bool MtlReader::operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                           std::map<std::string, int>* map, std::string* warn,
                           std::string* err) {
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

bool MtlReader::load(const std::string& name, int line,
                     std::vector<tinyobj::material_t>* materials,
                     std::map<std::string, int>* map) {
    const fs::path p = locate_file(obj_dir_, name);
    std::error_code ec;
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

}  // namespace ptcr::obj

// The `.scn` tokenizer (engine/loaders/scn_tokenizer.h).
#include "engine/loaders/scn_tokenizer.h"

#include <cstddef>

#include "engine/loaders/text_util.h"

namespace ptcr::scn {

namespace {

Field make_field(const std::string& word) {
    Field f;
    f.text = word;
    size_t eq = word.find('=');
    f.key = eq == std::string::npos ? word : word.substr(0, eq);
    f.value = eq == std::string::npos ? "" : word.substr(eq + 1);
    return f;
}

std::vector<Field> make_fields(const std::vector<std::string>& words, size_t first) {
    std::vector<Field> out;
    for (size_t k = first; k < words.size(); ++k) out.push_back(make_field(words[k]));
    return out;
}

/// `line`: trimmed, not empty, not a section line.
ObjectStatement object_statement(const FileLoc& loc, const std::string& line) {
    ObjectStatement st;
    st.loc = loc;
    size_t brace = line.find('{');
    std::vector<std::string> head = text::split_words(line.substr(0, brace));
    if (!head.empty()) st.type = head[0];
    st.fields = make_fields(head, 1);
    if (brace == std::string::npos) return st;
    st.has_brace = true;
    std::string rest = line.substr(brace + 1);
    size_t close = rest.find('}');
    st.has_close = close != std::string::npos;
    st.body = st.has_close ? rest.substr(0, close) : rest;
    st.opens_block = text::trim_space(rest).empty();
    return st;
}

/// Reads the block of the object on line index `i` into `st` and leaves `i` on its last line
/// (the closing '}' line, or the line before the '*' line that ends it, or the last line).
void read_block(const std::string& path, const std::vector<std::string>& lines, size_t& i,
                ObjectStatement& st) {
    for (size_t j = i + 1; j < lines.size(); ++j) {
        std::string row = text::trim_space(lines[j]);
        if (!row.empty() && row[0] == '}') {
            st.block_closed = true;
            i = j;
            return;
        }
        if (row.empty()) continue;
        if (row[0] == '*') {
            i = j - 1;  // the section line is read again by the caller
            return;
        }
        st.block.push_back({{path, static_cast<int>(j) + 1}, std::move(row)});
    }
    i = lines.size() - 1;
}

/// `line`: trimmed, not empty, not a section line.
MaterialStatement material_statement(const FileLoc& loc, const std::string& line) {
    MaterialStatement st;
    st.loc = loc;
    std::vector<std::string> words = text::split_words(line);
    if (!words.empty()) st.keyword = words[0];
    st.fields = make_fields(words, 1);
    return st;
}

ParamStatement param_statement(const FileLoc& loc, const std::string& line) {
    ParamStatement st;
    st.loc = loc;
    size_t eq = line.find('=');
    if (eq == std::string::npos) return st;
    st.has_equals = true;
    st.key = text::trim_space(line.substr(0, eq));
    st.value = text::trim_space(line.substr(eq + 1));
    return st;
}

}  // namespace

Tokens tokenize(const std::string& path, const std::vector<std::string>& lines) {
    Tokens t;
    t.line_count = static_cast<int>(lines.size());
    int section = -1;  // -1 before the first '*' line; 0 objects, 1 materials, 2 params
    for (size_t i = 0; i < lines.size(); ++i) {
        std::string line = text::trim_space(lines[i]);
        if (line.empty()) continue;
        const FileLoc loc{path, static_cast<int>(i) + 1};
        if (line[0] == '*') {
            ++t.section_lines;
            if (++section > 2) t.extra_sections.push_back(loc);
            continue;
        }
        if (section == 0) {
            t.objects.push_back(object_statement(loc, line));
            if (t.objects.back().opens_block) read_block(path, lines, i, t.objects.back());
        } else if (section == 1) {
            t.materials.push_back(material_statement(loc, line));
        } else if (section == 2) {
            t.params.push_back(param_statement(loc, line));
        }
    }
    return t;
}

}  // namespace ptcr::scn

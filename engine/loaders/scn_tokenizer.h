#pragma once
// The lexical half of the PTCR 2.0 `.scn` importer (engine/loaders/scn_loader.h): a file's
// lines become the statements of its three sections, split into words and `key=value` fields,
// each with its FileLoc. Nothing here knows what a key means or reports anything; the
// translator (engine/loaders/scn_translator.h) turns the statements into a SceneDesc. The
// format is described in docs/history.md#the-scn-format. Not part of the engine's API.
#include <string>
#include <vector>

#include "engine/diagnostics.h"

namespace ptcr::scn {

/// One blank-separated word of an object or material line, split at its first '='.
struct Field {
    std::string text;   ///< the word as written
    std::string key;    ///< before the first '=' (the whole word when it has none)
    std::string value;  ///< after the first '=' (empty when it has none)
};

/// A line of an object's block: one primitive's comma-separated numbers.
struct BlockLine {
    FileLoc loc;
    std::string text;  ///< trimmed, never empty
};

/// A line of the first section (objects): `TYPE key=value ... {BODY`.
struct ObjectStatement {
    FileLoc loc;
    std::string type;           ///< the first word before '{'; empty when there is none
    std::vector<Field> fields;  ///< the other words before '{'
    bool has_brace = false;     ///< the line has a '{'
    bool has_close = false;     ///< a '}' follows that '{' on the line
    /// The text between '{' and the first '}' after it (to the end of the line when there is
    /// none), untrimmed; empty without a '{'.
    std::string body;
    /// Only blanks follow the '{': the lines after it up to one starting with '}' are the
    /// object's block (also when the translator rejects the object, so they are never read as
    /// objects). A line starting with '*' or the end of the file ends a block too.
    bool opens_block = false;
    std::vector<BlockLine> block;  ///< the block's non-empty lines, without the closing one
    bool block_closed = false;     ///< the block ended at a line starting with '}'
};

/// A line of the second section (materials): its first word and the `key=value` fields after it.
struct MaterialStatement {
    FileLoc loc;
    std::string keyword;  ///< the first word (`albedo` in a valid line)
    std::vector<Field> fields;
};

/// A line of the third section (params): `key=value`, split at the first '='.
struct ParamStatement {
    FileLoc loc;
    bool has_equals = false;  ///< false: the line has no '=' (key and value are empty)
    std::string key;          ///< trimmed
    std::string value;        ///< trimmed; may contain blanks
};

/// A whole `.scn` file as statements. Each line is trimmed of whitespace first; empty lines
/// are skipped. Every line starting with '*' starts the next section (their names are not
/// read, only their order counts); lines before the first one and in sections after the third
/// are dropped.
struct Tokens {
    int line_count = 0;             ///< lines in the file
    int section_lines = 0;          ///< lines starting with '*'
    std::vector<FileLoc> extra_sections;  ///< the '*' lines after the third, in file order
    std::vector<ObjectStatement> objects;
    std::vector<MaterialStatement> materials;
    std::vector<ParamStatement> params;
};

/// Splits `lines` (the file's lines without their '\n'; a CRLF file's '\r' is trimmed away)
/// into statements located in `path`.
Tokens tokenize(const std::string& path, const std::vector<std::string>& lines);

}  // namespace ptcr::scn

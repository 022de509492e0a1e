#pragma once
// Internals of the OBJ importer: the text helpers only it needs (tinyobjloader's stream source,
// its mtllib splitting and message line numbers). The generic ones (file bytes, lines,
// trimming, words) are in engine/loaders/text_util.h. Not part of the engine's API.
#include <cstddef>
#include <streambuf>
#include <string>
#include <vector>

namespace ptcr::obj {

/// An istream source over memory, so tinyobjloader parses without another copy. Reading never
/// writes to the get area (tinyobjloader does not put characters back), so read-only memory
/// is fine.
class MemoryBuf : public std::streambuf {
  public:
    MemoryBuf(const char* data, size_t size) {
        char* p = const_cast<char*>(data);
        setg(p, p, p + size);
    }
};

/// tinyobjloader's SplitString for mtllib: blank-separated, backslash escapes the next char.
std::vector<std::string> split_mtllib(const std::string& s);

/// The number after "line " in a tinyobjloader message, or 0.
int line_in_message(const std::string& msg);

}  // namespace ptcr::obj

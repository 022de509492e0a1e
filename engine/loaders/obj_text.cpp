// Text helpers only the OBJ importer needs (engine/loaders/obj_text.h).
#include "engine/loaders/obj_text.h"

#include <cctype>
#include <cstdlib>

namespace ptcr::obj {

std::vector<std::string> split_mtllib(const std::string& s) {
    std::vector<std::string> out;
    std::string token;
    bool escaping = false;
    for (char ch : s) {
        if (escaping) {
            escaping = false;
        } else if (ch == '\\') {
            escaping = true;
            continue;
        } else if (ch == ' ') {
            if (!token.empty()) out.push_back(token);
            token.clear();
            continue;
        }
        token += ch;
    }
    if (!token.empty()) out.push_back(token);
    return out;
}

int line_in_message(const std::string& msg) {
    size_t p = msg.find("line ");
    while (p != std::string::npos) {
        size_t q = p + 5;
        if (q < msg.size() && std::isdigit(static_cast<unsigned char>(msg[q])))
            return std::atoi(msg.c_str() + q);
        p = msg.find("line ", q);
    }
    return 0;
}

}  // namespace ptcr::obj

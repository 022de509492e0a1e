#include "engine/diagnostics.h"

namespace ptcr {

std::string format_diagnostic(const Diagnostic& d) {
    std::string s;
    switch (d.severity) {
        case Severity::Info: s = "info: "; break;
        case Severity::Warning: s = "warning: "; break;
        case Severity::Error: s = "error: "; break;
    }
    if (!d.loc.file.empty()) {
        s.append(d.loc.file);
        if (d.loc.line > 0) {
            s.push_back(':');
            s.append(std::to_string(d.loc.line));
        }
        s.append(": ");
    }
    s.append(d.message);
    return s;
}

void Diagnostics::error(FileLoc loc, std::string message) {
    items_.push_back({Severity::Error, std::move(loc), std::move(message)});
}
void Diagnostics::warning(FileLoc loc, std::string message) {
    items_.push_back({Severity::Warning, std::move(loc), std::move(message)});
}
void Diagnostics::info(FileLoc loc, std::string message) {
    items_.push_back({Severity::Info, std::move(loc), std::move(message)});
}
bool Diagnostics::has_errors() const {
    for (const auto& d : items_)
        if (d.severity == Severity::Error) return true;
    return false;
}
void Diagnostics::append(const Diagnostics& other) {
    items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

}  // namespace ptcr

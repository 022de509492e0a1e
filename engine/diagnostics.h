#pragma once
// Errors and warnings about input, as data: a loader never exits or throws across its API.
#include <string>
#include <vector>

namespace ptcr {

enum class Severity { Info, Warning, Error };

/// Where in an input something is: file plus 1-based line (0 = unknown).
struct FileLoc {
    std::string file;
    int line = 0;
};

struct Diagnostic {
    Severity severity = Severity::Error;
    FileLoc loc;
    std::string message;
};

/// "error: FILE:LINE: message" (the line is omitted when unknown, the file when empty).
std::string format_diagnostic(const Diagnostic& d);

/// Collects diagnostics from a load or bake.
class Diagnostics {
public:
    void error(FileLoc loc, std::string message);
    void warning(FileLoc loc, std::string message);
    void info(FileLoc loc, std::string message);
    bool has_errors() const;
    const std::vector<Diagnostic>& all() const { return items_; }
    void append(const Diagnostics& other);

private:
    std::vector<Diagnostic> items_;
};

}  // namespace ptcr

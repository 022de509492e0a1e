#pragma once
// Errors and warnings about input, as data: a loader never exits or throws across its API.
#include <optional>
#include <string>
#include <vector>

namespace ptcr {

/// The outcome of an action that produces nothing but can fail with one message (writing a
/// file, creating a window): empty on success, else the message, naming the file when there is
/// one. The project's three shapes of failure (docs/architecture.md, "Conventions"): input files give
/// Diagnostics with FileLoc in a result struct (LoadResult, ImageLoadResult); actions give a
/// Failure; a value that may be missing is a std::optional of the value (never of the message).
using Failure = std::optional<std::string>;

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

#pragma once
// The viewer's messages (loads, saves, diagnostics, errors): the newest kMaxEntries, echoed
// to stderr, and when the Messages window shows them (ui/panels/view_panels.h). GL-free and
// ImGui-free (ptcr_view_core).
#include <chrono>
#include <string>
#include <vector>

namespace ptcr::ui {

struct MessageLog {
    using Clock = std::chrono::steady_clock;
    static constexpr size_t kMaxEntries = 50;
    static constexpr double kShowSeconds = 6.0;  ///< how long a message keeps the window open

    struct Entry {
        std::string text;
        bool error = false;
    };
    std::vector<Entry> entries;   ///< oldest first
    Clock::time_point last_time;  ///< of the newest message
    bool unread_error = false;    ///< an error was added since the last dismiss()
    bool echo = true;             ///< add() also prints to stderr (tests turn it off)

    /// Appends a message (dropping the oldest beyond kMaxEntries) at `now`. Echoed to stderr,
    /// errors prefixed "error: " unless the text is already tagged "error: " or "warning: ".
    void add(const std::string& text, bool error, Clock::time_point now = Clock::now());
    /// The window's Dismiss button: forgets every message and the unread error.
    void dismiss();
    /// The window shows while something loads, for kShowSeconds after the newest message, and
    /// until errors are dismissed; never without messages.
    bool visible(bool loading, Clock::time_point now) const;
};

}  // namespace ptcr::ui

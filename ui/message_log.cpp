#include "ui/message_log.h"

#include <cstdio>

namespace ptcr::ui {

void MessageLog::add(const std::string& text, bool error, Clock::time_point now) {
    entries.push_back({text, error});
    last_time = now;
    unread_error |= error;
    if (entries.size() > kMaxEntries) entries.erase(entries.begin());
    if (!echo) return;
    const bool tagged = text.rfind("error: ", 0) == 0 || text.rfind("warning: ", 0) == 0;
    std::fprintf(stderr, "%s%s\n", error && !tagged ? "error: " : "", text.c_str());
}

void MessageLog::dismiss() {
    entries.clear();
    unread_error = false;
}

bool MessageLog::visible(bool loading, Clock::time_point now) const {
    if (entries.empty()) return false;
    const double age = std::chrono::duration<double>(now - last_time).count();
    return loading || unread_error || age <= kShowSeconds;
}

}  // namespace ptcr::ui

#include "progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace ptcr::cli {

bool stderr_is_terminal() { return isatty(STDERR_FILENO) != 0; }

void draw_progress(double fraction, uint64_t spp_done, uint64_t spp_target, double mrays,
                   double eta) {
    const int width = 30;
    if (!(fraction >= 0.0)) fraction = 0.0;
    if (fraction > 1.0) fraction = 1.0;
    int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<size_t>(filled), '#');
    bar.append(static_cast<size_t>(width - filled), '.');
    char eta_s[32] = "--:--";
    if (std::isfinite(eta) && eta >= 0.0) {
        auto e = static_cast<long>(eta + 0.5);
        std::snprintf(eta_s, sizeof eta_s, "%ld:%02ld", e / 60, e % 60);
    }
    char target_s[32] = "";
    if (spp_target > 0) std::snprintf(target_s, sizeof target_s, "/%llu", static_cast<unsigned long long>(spp_target));
    std::fprintf(stderr, "\r[%s] %3d%%  %llu%s spp  %.1f Mrays/s  %s left   ", bar.c_str(),
                 static_cast<int>(fraction * 100.0), static_cast<unsigned long long>(spp_done), target_s,
                 mrays, eta_s);
    std::fflush(stderr);
}

void finish_progress() {
    std::fprintf(stderr, "\r%*s\r", 90, "");
    std::fflush(stderr);
}

}  // namespace ptcr::cli

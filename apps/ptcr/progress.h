#pragma once
// A one-line terminal progress bar with rate and ETA, drawn on stderr.
#include <cstdint>

namespace ptcr::cli {

/// True when stderr is a terminal.
bool stderr_is_terminal();

/// Draws "[#####.....]  45%  29/64 spp  12.3 Mrays/s  0:04 left". `fraction` in [0,1].
void draw_progress(double fraction, uint64_t spp_done, uint64_t spp_target, double mrays_per_s,
                   double eta_seconds);
void finish_progress();

}  // namespace ptcr::cli

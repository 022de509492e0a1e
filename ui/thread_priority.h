#pragma once
// The viewer's background threads (baking and rendering, denoising, the selection mask) run at
// a lower priority than the UI thread, so the window stays responsive on a busy machine.

namespace ptcr::ui {

/// Lowers the calling thread's priority by `nice` (Linux nice; threads it starts afterwards,
/// OpenMP teams included, inherit it). `nice` <= 0, or a platform without per-thread nice: no
/// change.
void lower_this_thread_priority(int nice);

}  // namespace ptcr::ui

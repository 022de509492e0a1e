#pragma once
// Refusing scenes that do not fit in memory before allocating them (docs/robustness.md): a load
// or bake that would need more than the machine has gives an error with the numbers, instead of
// the kernel's OOM killer ending the program (and the viewer's unsaved edits with it).
#include <cstdint>
#include <optional>
#include <string>

namespace ptcr {

/// Bytes of memory this process may still use: the kernel's MemAvailable, or less under a
/// cgroup memory limit. 0 when unknown (no check is made then).
uint64_t available_memory_bytes();

/// "1.5 GiB", "320 MiB", "12 KiB".
std::string format_bytes(uint64_t bytes);

/// Estimates (measured on the Stanford dragon: 871k triangles load and bake in 209 MB).
inline constexpr uint64_t kLoadBytesPerVertex = 64;    ///< positions, normals, tangents, UVs, colours
inline constexpr uint64_t kLoadBytesPerIndex = 4;
inline constexpr uint64_t kBakeBytesPerTriangle = 160;  ///< triangles, attributes, BVH, lights

/// An error message when `need` bytes exceed `budget` (0: available_memory_bytes()), else none.
/// `what` says what needs them ("loading 12M triangles").
std::optional<std::string> check_memory(uint64_t need, uint64_t budget, const std::string& what);

}  // namespace ptcr

#pragma once
// The version under which the viewer sends a scene to the render controller: which document
// (documents opened so far) and which edit of it (Document::version()), packed into the
// controller's 64-bit scene version so that a new document never reuses an old key.
#include <cstdint>

namespace ptcr::ui {

struct SceneVersion {
    static constexpr int kEditBits = 40;
    static constexpr uint64_t kEditMask = (uint64_t(1) << kEditBits) - 1;
    uint64_t generation = 0;  ///< documents opened so far
    uint64_t edit = 0;        ///< the document's version (below 2^40)

    uint64_t key() const { return (generation << kEditBits) | (edit & kEditMask); }
    static SceneVersion from_key(uint64_t key) { return {key >> kEditBits, key & kEditMask}; }
    bool operator==(const SceneVersion&) const = default;
};

}  // namespace ptcr::ui

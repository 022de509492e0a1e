#pragma once
// The editable document of the interactive viewer: a SceneDesc with undo/redo, selection, a
// change log for the renderer and saving. GL-free (CMake target `ptcr_editor`).
//
// Undo history. Meshes and images can be huge (an 871k-triangle dragon), so undo snapshots never
// copy them: inside a Document, `meshes` and `images` are APPEND-ONLY (deleting an object keeps
// its mesh; importing appends). A snapshot (SceneSnapshot) holds everything else (objects,
// materials, textures, lights, cameras, background, sun, fog, settings, the name) plus the mesh
// and image counts. Undoing a step that appended meshes/images moves them out of the scene into
// the redo entry (no copy), and redoing moves them back. History is bounded (kMaxUndoSteps and
// kMaxHistoryBytes, oldest steps dropped first).
//
// Edit protocol. Every change goes through an edit step:
//     doc.begin_edit("Roughness");          // snapshot taken here (nested calls join the step)
//     doc.scene_for_edit().materials[m].roughness = v;
//     doc.update_edit(ChangeKind::Materials);  // optional: signals a live change now
//     ...more frames of the same drag: assign, update_edit...
//     doc.end_edit(ChangeKind::Materials);  // closes the step: one undo entry
// update_edit bumps version() and records the change WITHOUT closing the undo step, so the
// renderer restarts on every frame of a slider drag while the drag stays one undo step.
// end_edit(ChangeKind::None) after no update_edit records nothing (a click without a change).
// Never remove or modify meshes/images through scene_for_edit() (append only).
//
// The viewer polls version(): when it differs from the last one seen, take_changes() tells what
// to re-bake (OR of every ChangeKind since the previous take_changes()). Display changes (tone
// mapping etc.) need no restart; notify() signals such view-only changes without an undo step.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostics.h"
#include "engine/scene_desc.h"

namespace ptcr {

/// What changed, as bit flags: tells the viewer what to re-bake or restart.
enum class ChangeKind : uint32_t {
    None = 0,
    Camera = 1,
    Display = 2,  ///< view-only (exposure, tone mapping, overlays): no render restart
    Materials = 4,
    Transforms = 8,
    Geometry = 16,  ///< objects added/removed, shapes or meshes changed
    Lighting = 32,  ///< lights, background, sun, fog
    Settings = 64,  ///< render settings (spp, bounces, sampler, size)
    Metadata = 128,  ///< names and other data the renderer ignores: undoable, no restart
    All = 255,
};
constexpr ChangeKind operator|(ChangeKind a, ChangeKind b) {
    return static_cast<ChangeKind>(static_cast<uint32_t>(a) | static_cast<uint32_t>(b));
}
constexpr ChangeKind operator&(ChangeKind a, ChangeKind b) {
    return static_cast<ChangeKind>(static_cast<uint32_t>(a) & static_cast<uint32_t>(b));
}
constexpr ChangeKind operator~(ChangeKind a) {
    return static_cast<ChangeKind>(~static_cast<uint32_t>(a) & static_cast<uint32_t>(ChangeKind::All));
}
constexpr ChangeKind& operator|=(ChangeKind& a, ChangeKind b) { return a = a | b; }
constexpr ChangeKind& operator&=(ChangeKind& a, ChangeKind b) { return a = a & b; }
/// True when `set` contains any bit of `flags`.
constexpr bool has_any(ChangeKind set, ChangeKind flags) { return (set & flags) != ChangeKind::None; }
/// True when a change of this kind invalidates the rendered image (not Display or Metadata).
constexpr bool needs_restart(ChangeKind k) { return has_any(k, ~(ChangeKind::Display | ChangeKind::Metadata)); }

/// Everything of a SceneDesc except mesh and image storage (which it only counts). By design
/// this type holds no MeshDesc or Image: an undo step costs the size of the small data only.
struct SceneSnapshot {
    std::string name;
    std::vector<MaterialDesc> materials;
    std::vector<ObjectDesc> objects;
    std::vector<CameraDesc> cameras;
    std::vector<TextureDesc> textures;
    std::vector<LightDesc> lights;
    BackgroundDesc background;
    SunDesc sun;
    FogDesc fog;
    RenderSettingsDesc settings;
    size_t mesh_count = 0, image_count = 0;
    int selected = -1;

    /// Approximate heap + inline size in bytes (for the history memory cap).
    size_t bytes() const;
};

class Document {
public:
    static constexpr size_t kMaxUndoSteps = 256;
    static constexpr size_t kMaxHistoryBytes = size_t(64) << 20;

    explicit Document(SceneDesc scene, std::string path = {});

    const SceneDesc& scene() const { return scene_; }
    /// Increments on every change (edits, live updates, undo, redo, notify).
    uint64_t version() const { return version_; }
    /// The kind of the most recent change.
    ChangeKind last_change() const { return last_change_; }
    /// OR of all change kinds since the previous call; clears them. For the viewer's re-bake.
    ChangeKind take_changes();
    /// The scene differs from the last saved (or loaded) state.
    bool dirty() const { return state_id_ != saved_state_id_; }
    /// The file the document was loaded from or last saved to (may be empty).
    const std::string& path() const { return path_; }

    // --- Edit steps (see the protocol at the top of this file) ---
    void begin_edit(std::string label);
    SceneDesc& scene_for_edit() { return scene_; }
    /// Signals a live change inside the open edit step: version() changes, the step stays open.
    /// Without an open step it behaves like begin_edit("Edit") + update_edit; close it later.
    void update_edit(ChangeKind kind);
    void end_edit(ChangeKind kind);
    /// Restores the state from before begin_edit and closes the step without an undo entry.
    void cancel_edit();
    bool edit_open() const { return edit_depth_ > 0; }
    /// An opaque tag naming who opened the current step (the UI uses widget ids, so that an
    /// edit of another widget starts a new step instead of joining). 0 when no step is open.
    void set_edit_tag(uint64_t tag) { if (edit_open()) edit_tag_ = tag; }
    uint64_t edit_tag() const { return edit_open() ? edit_tag_ : 0; }
    /// A view-only change (no undo step, not dirty): bumps version() with `kind`.
    void notify(ChangeKind kind);

    bool undo();
    bool redo();
    bool can_undo() const { return !undo_.empty() && !edit_open(); }
    bool can_redo() const { return !redo_.empty() && !edit_open(); }
    std::string undo_label() const { return undo_.empty() ? std::string() : undo_.back().label; }
    std::string redo_label() const { return redo_.empty() ? std::string() : redo_.back().label; }
    size_t undo_steps() const { return undo_.size(); }
    /// Bytes held by the undo and redo history (snapshots; never mesh or image data).
    size_t history_bytes() const;

    // --- Selection (not an undo step; restored by undo/redo) ---
    int selected() const { return selected_; }
    /// Selects object `object` (-1 or out of range clears the selection).
    void select(int object);

    // --- Object operations, each one undo step (or part of an open step) ---
    void delete_object(int object);
    /// Appends a copy of `object` (same mesh and material) named "<name> copy"; selects and
    /// returns it (-1 when `object` is out of range).
    int duplicate_object(int object);
    /// Appends `object`; with `new_material` also appends that material and assigns it. Selects
    /// and returns the new object.
    int add_object(ObjectDesc object, std::optional<MaterialDesc> new_material = {});
    /// Sets an object's world transform. With `merge_with_previous`, when the newest undo step
    /// is a transform of the same object and nothing happened since, the change joins that step
    /// (a whole mouse drag becomes one undo step).
    void set_object_transform(int object, const Mat4d& transform, bool merge_with_previous);
    /// Appends every object, mesh, material, texture, image, camera and light of `other`, with
    /// all indices remapped. Background, sun, fog and settings of `other` are ignored. Returns
    /// the new object indices.
    std::vector<int> import_scene(SceneDesc other);
    /// Writes the native JSON scene (engine/loaders/native_scene.h, atomic). Meshes and images
    /// nothing uses any more (kept in memory for undo) are left out of the file, indices
    /// remapped. On success the document takes `path` and is no longer dirty; failures and
    /// warnings go to `diagnostics`.
    bool save(const std::string& path, Diagnostics& diagnostics);

private:
    struct Entry {
        std::string label;
        SceneSnapshot snapshot;
        uint64_t state_id = 0;
        ChangeKind kind = ChangeKind::None;
        int merge_object = -1;  ///< set_object_transform merge key, -1 = not mergeable
        /// Meshes/images detached by undo (appended after `snapshot`), given back on redo.
        CowList<MeshDesc> meshes;
        CowList<Image> images;
    };

    SceneSnapshot snapshot() const;
    /// Restores `e.snapshot` into the scene, moving meshes/images beyond its counts into
    /// `detached` (and taking any of `e`'s detached ones back first).
    void restore(Entry& e, Entry& detached);
    void changed(ChangeKind kind);
    void push_undo(Entry e);
    void trim_history();
    bool valid_object(int i) const { return i >= 0 && i < static_cast<int>(scene_.objects.size()); }

    SceneDesc scene_;
    std::string path_;
    uint64_t version_ = 0;
    ChangeKind last_change_ = ChangeKind::None;
    ChangeKind pending_ = ChangeKind::None;
    int selected_ = -1;

    std::vector<Entry> undo_, redo_;
    uint64_t state_id_ = 0, saved_state_id_ = 0, next_state_id_ = 1;

    // The open edit step.
    int edit_depth_ = 0;
    uint64_t edit_tag_ = 0;
    Entry open_;
    ChangeKind open_signalled_ = ChangeKind::None;  ///< kinds already announced by update_edit
    int open_merge_object_ = -1;
    uint64_t merge_state_id_ = 0;  ///< state produced by the newest mergeable transform step
};

}  // namespace ptcr

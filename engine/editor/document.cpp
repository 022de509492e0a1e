#include "engine/editor/document.h"

#include <algorithm>
#include <utility>

#include "engine/material_slots.h"
#include "engine/loaders/native_scene.h"

namespace ptcr {

namespace {

template <class T>
size_t vector_bytes(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}

}  // namespace

size_t SceneSnapshot::bytes() const {
    size_t b = sizeof(*this) + name.capacity() + vector_bytes(materials) + vector_bytes(objects) +
               vector_bytes(cameras) + vector_bytes(textures) + vector_bytes(lights) +
               background.path.capacity();
    for (const MaterialDesc& m : materials) b += m.name.capacity();
    for (const ObjectDesc& o : objects) b += o.name.capacity();
    for (const CameraDesc& c : cameras) b += c.name.capacity();
    for (const TextureDesc& t : textures) b += t.name.capacity();
    for (const LightDesc& l : lights) b += l.name.capacity();
    return b;
}

Document::Document(SceneDesc scene, std::string path) : scene_(std::move(scene)), path_(std::move(path)) {}

ChangeKind Document::take_changes() {
    ChangeKind k = pending_;
    pending_ = ChangeKind::None;
    return k;
}

void Document::changed(ChangeKind kind) {
    ++version_;
    last_change_ = kind;
    pending_ |= kind;
}

SceneSnapshot Document::snapshot() const {
    SceneSnapshot s;
    s.name = scene_.name;
    s.materials = scene_.materials;
    s.objects = scene_.objects;
    s.cameras = scene_.cameras;
    s.textures = scene_.textures;
    s.lights = scene_.lights;
    s.background = scene_.background;
    s.sun = scene_.sun;
    s.fog = scene_.fog;
    s.settings = scene_.settings;
    s.mesh_count = scene_.meshes.size();
    s.image_count = scene_.images.size();
    s.selected = selected_;
    return s;
}

void Document::restore(Entry& e, Entry& detached) {
    // Give back meshes/images that an earlier undo detached into `e` (a redo of an import).
    scene_.meshes.append(std::move(e.meshes));
    scene_.images.append(std::move(e.images));
    // Detach what was appended after the snapshot (an undo of an import or add).
    SceneSnapshot& s = e.snapshot;
    if (scene_.meshes.size() > s.mesh_count) scene_.meshes.move_tail_to(s.mesh_count, detached.meshes);
    if (scene_.images.size() > s.image_count) scene_.images.move_tail_to(s.image_count, detached.images);
    scene_.name = std::move(s.name);
    scene_.materials = std::move(s.materials);
    scene_.objects = std::move(s.objects);
    scene_.cameras = std::move(s.cameras);
    scene_.textures = std::move(s.textures);
    scene_.lights = std::move(s.lights);
    scene_.background = std::move(s.background);
    scene_.sun = s.sun;
    scene_.fog = s.fog;
    scene_.settings = s.settings;
    selected_ = valid_object(s.selected) ? s.selected : -1;
    state_id_ = e.state_id;
}

size_t Document::history_bytes() const {
    size_t b = 0;
    for (const Entry& e : undo_) b += e.snapshot.bytes() + e.label.capacity();
    for (const Entry& e : redo_) b += e.snapshot.bytes() + e.label.capacity();
    return b;
}

void Document::trim_history() {
    size_t bytes = history_bytes();
    size_t drop = 0;
    while (undo_.size() - drop > kMaxUndoSteps ||
           (bytes > kMaxHistoryBytes && undo_.size() - drop > 1)) {
        bytes -= undo_[drop].snapshot.bytes() + undo_[drop].label.capacity();
        ++drop;
    }
    undo_.erase(undo_.begin(), undo_.begin() + static_cast<std::ptrdiff_t>(drop));
}

void Document::push_undo(Entry e) {
    undo_.push_back(std::move(e));
    redo_.clear();  // drops meshes/images detached by undone imports too
    trim_history();
}

// --- Edit steps ---

void Document::begin_edit(std::string label) {
    if (edit_depth_++ > 0) return;  // nested: joins the open step
    edit_tag_ = 0;
    open_ = Entry{};
    open_.label = std::move(label);
    open_.snapshot = snapshot();
    open_.state_id = state_id_;
    open_signalled_ = ChangeKind::None;
    open_merge_object_ = -1;
}

void Document::update_edit(ChangeKind kind) {
    if (!edit_open()) begin_edit("Edit");
    open_.kind |= kind;
    open_signalled_ |= kind;
    changed(kind);
}

void Document::end_edit(ChangeKind kind) {
    if (!edit_open()) return;
    open_.kind |= kind;
    ChangeKind unsignalled = kind & ~open_signalled_;
    open_signalled_ |= kind;
    if (--edit_depth_ > 0) {
        if (unsignalled != ChangeKind::None) changed(unsignalled);
        return;
    }
    if (open_.kind == ChangeKind::None) return;  // nothing changed: no undo step
    if (unsignalled != ChangeKind::None) changed(unsignalled);
    open_.merge_object = open_merge_object_;
    push_undo(std::move(open_));
    open_ = Entry{};
    state_id_ = next_state_id_++;
}

void Document::cancel_edit() {
    if (!edit_open()) return;
    edit_depth_ = 0;
    Entry dropped;
    ChangeKind k = open_.kind;
    restore(open_, dropped);
    open_ = Entry{};
    if (k != ChangeKind::None) changed(k);
}

void Document::notify(ChangeKind kind) { changed(kind); }

bool Document::undo() {
    if (!can_undo()) return false;
    Entry e = std::move(undo_.back());
    undo_.pop_back();
    Entry r;
    r.label = e.label;
    r.kind = e.kind;
    r.snapshot = snapshot();
    r.state_id = state_id_;
    restore(e, r);
    redo_.push_back(std::move(r));
    changed(e.kind);
    return true;
}

bool Document::redo() {
    if (!can_redo()) return false;
    Entry r = std::move(redo_.back());
    redo_.pop_back();
    Entry u;
    u.label = r.label;
    u.kind = r.kind;
    u.snapshot = snapshot();
    u.state_id = state_id_;
    restore(r, u);
    undo_.push_back(std::move(u));  // keeps the rest of the redo stack
    trim_history();
    changed(r.kind);
    return true;
}

// --- Selection and object operations ---

void Document::select(int object) { selected_ = valid_object(object) ? object : -1; }

void Document::delete_object(int object) {
    if (!valid_object(object)) return;
    begin_edit("Delete " + scene_.objects[static_cast<size_t>(object)].name);
    scene_.objects.erase(scene_.objects.begin() + object);
    if (selected_ == object) selected_ = -1;
    else if (selected_ > object) --selected_;
    end_edit(ChangeKind::Geometry);
}

int Document::duplicate_object(int object) {
    if (!valid_object(object)) return -1;
    ObjectDesc copy = scene_.objects[static_cast<size_t>(object)];
    copy.name += " copy";
    begin_edit("Duplicate " + scene_.objects[static_cast<size_t>(object)].name);
    int id = scene_.add_object(std::move(copy));
    selected_ = id;
    end_edit(ChangeKind::Geometry);
    return id;
}

int Document::add_object(ObjectDesc object, std::optional<MaterialDesc> new_material) {
    begin_edit("Add " + object.name);
    ChangeKind kind = ChangeKind::Geometry;
    if (new_material) {
        object.material = scene_.add_material(std::move(*new_material));
        kind |= ChangeKind::Materials;
    }
    int id = scene_.add_object(std::move(object));
    selected_ = id;
    end_edit(kind);
    return id;
}

void Document::set_object_transform(int object, const Mat4d& transform, bool merge_with_previous) {
    if (!valid_object(object)) return;
    ObjectDesc& o = scene_.objects[static_cast<size_t>(object)];
    if (edit_open()) {  // part of an open step
        o.transform = transform;
        update_edit(ChangeKind::Transforms);
        return;
    }
    bool merge = merge_with_previous && redo_.empty() && !undo_.empty() &&
                 undo_.back().merge_object == object && undo_.back().kind == ChangeKind::Transforms &&
                 state_id_ == merge_state_id_;
    if (merge) {
        o.transform = transform;
        state_id_ = merge_state_id_ = next_state_id_++;
        changed(ChangeKind::Transforms);
        return;
    }
    begin_edit("Move " + o.name);
    open_merge_object_ = object;
    scene_.objects[static_cast<size_t>(object)].transform = transform;
    end_edit(ChangeKind::Transforms);
    merge_state_id_ = state_id_;
}

std::vector<int> Document::import_scene(SceneDesc other) {
    const auto mesh_off = static_cast<int32_t>(scene_.meshes.size());
    const auto mat_off = static_cast<int32_t>(scene_.materials.size());
    const auto tex_off = static_cast<int32_t>(scene_.textures.size());
    const auto img_off = static_cast<int32_t>(scene_.images.size());
    auto remap = [](int32_t id, int32_t off, size_t count) {
        return id >= 0 && static_cast<size_t>(id) < count ? id + off : -1;
    };
    begin_edit("Import " + (other.name.empty() ? std::string("scene") : other.name));
    for (TextureDesc& t : other.textures) t.image = remap(t.image, img_off, other.images.size());
    for (MaterialDesc& m : other.materials)
        for_each_texture_slot(m, [&](const TextureSlotInfo&, TextureSlot& s) {
            s.texture = remap(s.texture, tex_off, other.textures.size());
        });
    std::vector<int> ids;
    for (ObjectDesc& o : other.objects) {
        o.mesh = remap(o.mesh, mesh_off, other.meshes.size());
        o.material = remap(o.material, mat_off, other.materials.size());
        ids.push_back(static_cast<int>(scene_.objects.size()));
        scene_.objects.push_back(std::move(o));
    }
    scene_.meshes.append(std::move(other.meshes));
    scene_.images.append(std::move(other.images));
    for (TextureDesc& t : other.textures) scene_.textures.push_back(std::move(t));
    for (MaterialDesc& m : other.materials) scene_.materials.push_back(std::move(m));
    for (CameraDesc& c : other.cameras) scene_.cameras.push_back(std::move(c));
    ChangeKind kind = ChangeKind::Geometry | ChangeKind::Materials;
    if (!other.lights.empty()) kind |= ChangeKind::Lighting;
    for (LightDesc& l : other.lights) scene_.lights.push_back(std::move(l));
    end_edit(kind);
    return ids;
}

bool Document::save(const std::string& path, Diagnostics& diagnostics) {
    // Meshes and images no object or texture uses any more (deleted objects keep theirs for
    // undo) are not written: they are moved into a compacted scene for the save, then back.
    const size_t nm = scene_.meshes.size(), ni = scene_.images.size();
    std::vector<char> mesh_used(nm, 0), image_used(ni, 0);
    for (const ObjectDesc& o : scene_.objects)
        if (o.mesh >= 0 && static_cast<size_t>(o.mesh) < nm) mesh_used[static_cast<size_t>(o.mesh)] = 1;
    for (const TextureDesc& t : scene_.textures)
        if (t.image >= 0 && static_cast<size_t>(t.image) < ni) image_used[static_cast<size_t>(t.image)] = 1;
    if (scene_.background.image >= 0 && static_cast<size_t>(scene_.background.image) < ni)
        image_used[static_cast<size_t>(scene_.background.image)] = 1;
    const bool compact = std::find(mesh_used.begin(), mesh_used.end(), 0) != mesh_used.end() ||
                         std::find(image_used.begin(), image_used.end(), 0) != image_used.end();

    std::string warnings;
    std::optional<std::string> err;
    if (!compact) {
        err = save_native_scene(scene_, path, &warnings);
    } else {
        SceneDesc out;
        out.name = scene_.name;
        out.materials = scene_.materials;
        out.objects = scene_.objects;
        out.cameras = scene_.cameras;
        out.textures = scene_.textures;
        out.lights = scene_.lights;
        out.background = scene_.background;
        out.sun = scene_.sun;
        out.fog = scene_.fog;
        out.settings = scene_.settings;
        std::vector<int32_t> mesh_map(nm, -1), image_map(ni, -1);
        for (size_t i = 0; i < nm; ++i)
            if (mesh_used[i]) {
                mesh_map[i] = static_cast<int32_t>(out.meshes.size());
                out.meshes.push_shared(scene_.meshes.shared(i));
            }
        for (size_t i = 0; i < ni; ++i)
            if (image_used[i]) {
                image_map[i] = static_cast<int32_t>(out.images.size());
                out.images.push_shared(scene_.images.shared(i));
            }
        auto remap = [](int32_t id, const std::vector<int32_t>& map) {
            return id >= 0 && static_cast<size_t>(id) < map.size() ? map[static_cast<size_t>(id)] : id;
        };
        for (ObjectDesc& o : out.objects) o.mesh = remap(o.mesh, mesh_map);
        for (TextureDesc& t : out.textures) t.image = remap(t.image, image_map);
        out.background.image = remap(out.background.image, image_map);
        err = save_native_scene(out, path, &warnings);
    }
    if (err) {
        diagnostics.error({path, 0}, *err);
        return false;
    }
    if (!warnings.empty()) diagnostics.warning({path, 0}, warnings);
    path_ = path;
    saved_state_id_ = state_id_;
    return true;
}

}  // namespace ptcr

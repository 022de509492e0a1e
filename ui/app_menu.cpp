// The main menu bar, modal dialogs (unsaved changes, drop: add or replace), background loading
// of scenes and environment maps, saving and screenshots.
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "engine/editor/manipulate.h"
#include "ui/app.h"
#include "ui/screenshot.h"

namespace ptcr::ui {

namespace {
const std::vector<std::string> kSceneExts = {".gltf", ".glb", ".obj", ".json", ".scn"};
const std::vector<std::string> kEnvExts = {".hdr", ".exr"};

std::string lower_ext(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}
bool has_ext(const std::vector<std::string>& exts, const std::string& path) {
    return std::find(exts.begin(), exts.end(), lower_ext(path)) != exts.end();
}
}  // namespace

void App::draw_menu() {
    if (!ImGui::BeginMainMenuBar()) return;
    if (ImGui::BeginMenu("File")) {
        if (ImGui::MenuItem("Open...", "Ctrl+O")) {
            dialog_purpose_ = DialogPurpose::Open;
            file_dialog_.open("Open scene", kSceneExts, false, doc_->path());
        }
        // Only native .json scenes are saved in place; an opened glTF / OBJ is saved as .json.
        if (ImGui::MenuItem("Save", "Ctrl+S", false, saves_in_place(doc_->path()))) save_as(doc_->path());
        if (ImGui::MenuItem("Save As...", "Ctrl+Shift+S")) {
            dialog_purpose_ = DialogPurpose::SaveAs;
            file_dialog_.open("Save scene as (native .json)", {".json"}, true, save_as_default(doc_->path()));
        }
        if (ImGui::MenuItem("Import (add to scene)...")) {
            dialog_purpose_ = DialogPurpose::Import;
            file_dialog_.open("Import into the scene", kSceneExts, false, doc_->path());
        }
        if (ImGui::MenuItem("Environment map...")) {
            dialog_purpose_ = DialogPurpose::Environment;
            file_dialog_.open("Environment map", kEnvExts, false, doc_->path());
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Screenshot (PNG + EXR)", "F12")) screenshot_render();
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Esc")) request_quit();
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        const std::string u = "Undo " + doc_->undo_label(), r = "Redo " + doc_->redo_label();
        if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, doc_->can_undo())) doc_->undo();
        if (ImGui::MenuItem(r.c_str(), "Ctrl+Y", false, doc_->can_redo())) doc_->redo();
        ImGui::Separator();
        const bool sel = doc_->selected() >= 0;
        if (ImGui::MenuItem("Duplicate", "Ctrl+D", false, sel)) doc_->duplicate_object(doc_->selected());
        if (ImGui::MenuItem("Delete", "Del", false, sel)) doc_->delete_object(doc_->selected());
        if (ImGui::MenuItem("Frame selection", "F")) frame_selection();
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        ImGui::MenuItem("Render settings", nullptr, &panels_.render);
        ImGui::MenuItem("Camera", nullptr, &panels_.camera);
        ImGui::MenuItem("Display", nullptr, &panels_.display);
        ImGui::MenuItem("Statistics", nullptr, &panels_.stats);
        ImGui::Separator();
        ImGui::MenuItem("Outline", nullptr, &panels_.outline);
        ImGui::MenuItem("Object inspector", nullptr, &panels_.inspector);
        ImGui::MenuItem("Material", nullptr, &panels_.material);
        ImGui::MenuItem("Lights", nullptr, &panels_.lights);
        ImGui::MenuItem("Sky, sun, background, fog", nullptr, &panels_.environment);
        ImGui::Separator();
        ImGui::MenuItem("Controls", nullptr, &panels_.help);
        ImGui::MenuItem("Selection outline", nullptr, &show_outline_);
        ImGui::Separator();
        if (ImGui::MenuItem("Hide all panels", "F1")) panels_.all_hidden = true;
        if (ImGui::MenuItem("Fly mode", "Tab", fly_mode_)) fly_mode_ = !fly_mode_;
        ImGui::EndMenu();
    }
    // First-time users look for the controls under Help.
    if (ImGui::BeginMenu("Help")) {
        ImGui::MenuItem("Mouse and keyboard controls", nullptr, &panels_.help);
        ImGui::TextDisabled("LMB drag: orbit, RMB drag: pan, wheel: zoom, click: select");
        ImGui::EndMenu();
    }
    RenderStats s = ctrl_.stats();
    ImGui::SameLine(ImGui::GetWindowWidth() - 420);
    ImGui::TextDisabled("%s%s  %llu spp  %.1f fps", doc_->dirty() ? "unsaved changes  " : "",
                        s.baking ? "baking..." : (s.paused ? "paused" : (s.finished ? "done" : "rendering")),
                        static_cast<unsigned long long>(s.spp),
                        double(1000.0f / std::max(1e-3f, times_.mean(times_.frame_ms))));
    ImGui::EndMainMenuBar();
}

void App::draw_modals() {
    if (auto path = file_dialog_.draw()) {
        switch (dialog_purpose_) {
            case DialogPurpose::Open: start_load(*path, LoadJob::Mode::Replace); break;
            case DialogPurpose::Import: start_load(*path, LoadJob::Mode::Import); break;
            case DialogPurpose::Environment: start_load(*path, LoadJob::Mode::Environment); break;
            case DialogPurpose::SaveAs: save_as(*path); break;
            case DialogPurpose::None: break;
        }
        dialog_purpose_ = DialogPurpose::None;
    }
    if (ask_quit_) {
        ImGui::OpenPopup("Unsaved changes");
        ask_quit_ = false;
    }
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::Text("The scene has unsaved changes. Quit anyway?");
        if (ImGui::Button("Quit without saving")) quit_ = true;
        ImGui::SameLine();
        if (saves_in_place(doc_->path()) && ImGui::Button("Save and quit")) {
            save_as(doc_->path());
            if (!doc_->dirty()) quit_ = true;
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
    }
    if (ask_drop_mode_) {
        ImGui::OpenPopup("Dropped scene");
        ask_drop_mode_ = false;
        drop_dialog_open_ = true;
    }
    if (ImGui::BeginPopupModal("Dropped scene", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        for (const std::string& p : pending_drops_) ImGui::TextUnformatted(p.c_str());
        for (const std::string& p : pending_env_drops_) ImGui::TextDisabled("then the environment map %s", p.c_str());
        ImGui::TextUnformatted(pending_drops_.size() > 1 ? "Add them to the current scene, or replace the scene (with the first, adding the others)?"
                                              : "Add it to the current scene, or replace the scene?");
        bool done = false;
        if (ImGui::Button("Add to scene")) {
            answer_drop(LoadJob::Mode::Import);
            done = true;
        }
        ImGui::SameLine();
        if (ImGui::Button("Replace")) {
            answer_drop(LoadJob::Mode::Replace);
            done = true;
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) {
            pending_drops_.clear();
            pending_env_drops_.clear();
            done = true;
        }
        if (done) {
            ImGui::CloseCurrentPopup();
            drop_dialog_open_ = false;
        }
        ImGui::EndPopup();
    }
}

void App::answer_drop(LoadJob::Mode mode) {
    for (size_t i = 0; i < pending_drops_.size(); ++i)
        start_load(pending_drops_[i], i == 0 ? mode : LoadJob::Mode::Import);
    for (const std::string& p : pending_env_drops_) start_load(p, LoadJob::Mode::Environment);
    pending_drops_.clear();
    pending_env_drops_.clear();
}

void App::request_quit() {
    if (doc_ && doc_->dirty()) ask_quit_ = true;
    else quit_ = true;
}

// Scene files wait for the "add or replace" answer (one dialog for everything dropped together);
// environment maps dropped with them load after them (a replaced scene keeps the map), alone
// at once. Anything else is reported and ignored.
void App::on_drop(int count, const char** paths) {
    if (!ask_drop_mode_ && !drop_dialog_open_) {
        pending_drops_.clear();  // a new drop
        pending_env_drops_.clear();
    }
    for (int i = 0; i < count; ++i) {
        std::string p = paths[i];
        if (has_ext(kEnvExts, p)) pending_env_drops_.push_back(p);
        else if (has_ext(kSceneExts, p)) pending_drops_.push_back(p);
        else message(p + ": not a scene (.gltf .glb .obj .json .scn) or environment map (.hdr .exr); ignored", true);
    }
    if (pending_drops_.empty()) answer_drop(LoadJob::Mode::Import);  // only maps: no question
    else if (opt_.drop_answer == "add") answer_drop(LoadJob::Mode::Import);
    else if (opt_.drop_answer == "replace") answer_drop(LoadJob::Mode::Replace);
    else ask_drop_mode_ = true;
}

void App::run_startup_actions() {
    startup_done_ = true;
    if (!opt_.drop.empty()) {
        std::vector<const char*> paths;
        for (const std::string& p : opt_.drop) paths.push_back(p.c_str());
        on_drop(static_cast<int>(paths.size()), paths.data());
    }
}

void App::start_load(const std::string& path, LoadJob::Mode mode) {
    if (load_) {
        queued_loads_.emplace_back(path, mode);
        message("queued " + path + " (after " + load_->path + ")");
        return;
    }
    LoadJob job;
    job.mode = mode;
    job.path = path;
    if (mode == LoadJob::Mode::Environment)
        job.image = std::async(std::launch::async, [path] { return load_image_file(path); });
    else
        job.scene = std::async(std::launch::async, [path, mode] {
            LoadedScene out{load_scene(path), nullptr};
            if (mode == LoadJob::Mode::Replace && out.result.scene)
                out.render_copy = std::make_shared<const SceneDesc>(*out.result.scene);
            return out;
        });
    load_ = std::move(job);
    message("loading " + path + " ...");
}

// Picks up a finished background load. A failed load leaves the current scene untouched.
void App::poll_load() {
    if (!load_) return;
    auto ready = [](auto& f) { return f.valid() && f.wait_for(std::chrono::seconds(0)) == std::future_status::ready; };
    if (load_->mode == LoadJob::Mode::Environment) {
        if (!ready(load_->image)) return;
        ImageLoadResult r = load_->image.get();
        if (!r.image) {
            message(load_->path + ": " + r.error, true);
        } else {
            doc_->begin_edit("Environment map");
            SceneDesc& s = doc_->scene_for_edit();
            // A model's default daylight goes with its sun: the map lights the scene alone.
            if (has_default_model_lighting(s)) {
                s.sun.enabled = false;
                message("the default sun is off: the environment map lights the scene (Environment panel: Sun)");
            }
            r.image->name = load_->path;
            s.background.kind = BackgroundDesc::Kind::Map;
            s.background.image = s.add_image(std::move(*r.image));
            s.background.path = load_->path;
            if (s.background.color == Vec3(0.0f)) s.background.color = Vec3(1.0f);
            doc_->end_edit(ChangeKind::Lighting);
            message("environment map " + load_->path);
        }
        load_.reset();
        start_queued_load();
        return;
    }
    if (!ready(load_->scene)) return;
    LoadedScene loaded = load_->scene.get();
    LoadResult& r = loaded.result;
    // Notes too: "no lights: using a daylight sky" tells why the model looks as it does.
    for (const Diagnostic& d : r.diagnostics.all()) message(format_diagnostic(d), d.severity == Severity::Error);
    if (!r.scene) {
        message(load_->path + ": not loaded; the current scene is unchanged", true);
        if (initial_load_) exit_code_ = 1;  // `ptcr view BAD-FILE` fails like `ptcr render`
    } else if (load_->mode == LoadJob::Mode::Import) {
        const std::string placed = fit_import(*r.scene);
        auto added = doc_->import_scene(std::move(*r.scene));
        message("imported " + std::to_string(added.size()) + " objects from " + load_->path + placed);
    } else {
        const bool builtin = load_->path.rfind("builtin:", 0) == 0;
        replace_document(std::move(*r.scene), builtin ? std::string() : load_->path, std::move(loaded.render_copy));
        message("opened " + load_->path);
    }
    initial_load_ = false;
    load_.reset();
    start_queued_load();
}

void App::start_queued_load() {
    if (load_ || queued_loads_.empty()) return;
    auto [path, mode] = queued_loads_.front();
    queued_loads_.pop_front();
    start_load(path, mode);
}

// An imported model goes where the user looks: its centre on the orbit target and, when it is
// far out of scale with the scene (a 2 m helmet in a 0.55 m Cornell box, a 6 cm avocado in a
// room), scaled uniformly to half the scene's size. Done to the loaded copy, so the import stays
// one undo step. Returns the note for the message ("" when the scene is empty).
std::string App::fit_import(SceneDesc& model) const {
    const Aabb3d scene_box = scene_world_bounds(doc_->scene());
    const Aabb3d box = scene_world_bounds(model, false);
    if (scene_box.empty() || box.empty()) return "";
    auto extent = [](const Aabb3d& b) {
        const Vec3d e = b.hi - b.lo;
        return std::max(e.x, std::max(e.y, e.z));
    };
    const double have = extent(box), want = extent(scene_box);
    if (!(have > 0.0) || !(want > 0.0) || !std::isfinite(have) || !std::isfinite(want)) return "";
    double k = 1.0;
    if (have > want || have < 0.1 * want) k = 0.5 * want / have;
    const Vec3d centre = 0.5 * (box.lo + box.hi);
    const Mat4d t = translation_matrix(cam_.target()) * scale_matrix(Vec3d(k)) * translation_matrix(-centre);
    for (ObjectDesc& o : model.objects) o.transform = t * o.transform;
    for (LightDesc& l : model.lights) l.transform = t * l.transform;
    char note[160];
    if (k != 1.0) std::snprintf(note, sizeof note, ", scaled by %.3g to fit the scene and centred on the view", k);
    else std::snprintf(note, sizeof note, ", centred on the view");
    return note;
}

void App::save_as(const std::string& path) {
    Diagnostics diag;
    const bool ok = doc_->save(path, diag);
    for (const Diagnostic& d : diag.all()) message(format_diagnostic(d), d.severity == Severity::Error);
    if (ok) {
        message("saved " + path);
        glfwSetWindowTitle(window_, ("PTCR - " + path).c_str());
    }
}

void App::screenshot_render() {
    DisplayImage img = ctrl_.image();
    if (!img.film) {
        message("nothing rendered yet", true);
        return;
    }
    std::string written;
    if (auto e = save_render(*img.film, disp_, ".", &written)) message(*e, true);
    else message("screenshot: " + written);
}

}  // namespace ptcr::ui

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
            dialogs_.browse(DialogState::Purpose::Open, "Open scene", kSceneExts, false, doc_->path());
        }
        // Only native .json scenes are saved in place; an opened glTF / OBJ is saved as .json.
        if (ImGui::MenuItem("Save", "Ctrl+S", false, saves_in_place(doc_->path()))) save_as(doc_->path());
        if (ImGui::MenuItem("Save As...", "Ctrl+Shift+S")) {
            dialogs_.browse(DialogState::Purpose::SaveAs, "Save scene as (native .json)", {".json"}, true,
                            save_as_default(doc_->path()));
        }
        if (ImGui::MenuItem("Import (add to scene)...")) {
            dialogs_.browse(DialogState::Purpose::Import, "Import into the scene", kSceneExts, false, doc_->path());
        }
        if (ImGui::MenuItem("Environment map...")) {
            dialogs_.browse(DialogState::Purpose::Environment, "Environment map", kEnvExts, false, doc_->path());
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
        Panels& panels = view_.panels;
        ImGui::MenuItem("Render settings", nullptr, &panels.render);
        ImGui::MenuItem("Camera", nullptr, &panels.camera);
        ImGui::MenuItem("Display", nullptr, &panels.display);
        ImGui::MenuItem("Statistics", nullptr, &panels.stats);
        ImGui::Separator();
        ImGui::MenuItem("Outline", nullptr, &panels.outline);
        ImGui::MenuItem("Object inspector", nullptr, &panels.inspector);
        ImGui::MenuItem("Material", nullptr, &panels.material);
        ImGui::MenuItem("Lights", nullptr, &panels.lights);
        ImGui::MenuItem("Sky, sun, background, fog", nullptr, &panels.environment);
        ImGui::Separator();
        ImGui::MenuItem("Controls", nullptr, &panels.help);
        ImGui::MenuItem("Selection outline", nullptr, &view_.show_outline);
        ImGui::Separator();
        if (ImGui::MenuItem("Hide all panels", "F1")) panels.all_hidden = true;
        if (ImGui::MenuItem("Fly mode", "Tab", view_.fly_mode)) view_.fly_mode = !view_.fly_mode;
        ImGui::EndMenu();
    }
    // First-time users look for the controls under Help.
    if (ImGui::BeginMenu("Help")) {
        ImGui::MenuItem("Mouse and keyboard controls", nullptr, &view_.panels.help);
        ImGui::TextDisabled("LMB drag: orbit, RMB drag: pan, wheel: zoom, click: select");
        ImGui::EndMenu();
    }
    RenderStats s = ctrl_.stats();
    ImGui::SameLine(ImGui::GetWindowWidth() - 420);
    ImGui::TextDisabled("%s%s  %llu spp  %.1f fps", doc_->dirty() ? "unsaved changes  " : "",
                        s.baking ? "baking..." : (s.paused ? "paused" : (s.finished ? "done" : "rendering")),
                        static_cast<unsigned long long>(s.spp),
                        double(1000.0f / std::max(1e-3f, clock_.times.mean(clock_.times.frame_ms))));
    ImGui::EndMainMenuBar();
}

void App::draw_modals() {
    using Purpose = DialogState::Purpose;
    if (auto path = dialogs_.file.draw()) {
        switch (dialogs_.purpose) {
            case Purpose::Open: start_load(*path, LoadJob::Mode::Replace); break;
            case Purpose::Import: start_load(*path, LoadJob::Mode::Import); break;
            case Purpose::Environment: start_load(*path, LoadJob::Mode::Environment); break;
            case Purpose::SaveAs: save_as(*path); break;
            case Purpose::None: break;
        }
        dialogs_.purpose = Purpose::None;
    }
    if (dialogs_.ask_quit) {
        ImGui::OpenPopup("Unsaved changes");
        dialogs_.ask_quit = false;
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
    if (dialogs_.ask_drop_mode) {
        ImGui::OpenPopup("Dropped scene");
        dialogs_.ask_drop_mode = false;
        dialogs_.drop_dialog_open = true;
    }
    if (ImGui::BeginPopupModal("Dropped scene", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        for (const std::string& p : dialogs_.pending_drops) ImGui::TextUnformatted(p.c_str());
        for (const std::string& p : dialogs_.pending_env_drops) ImGui::TextDisabled("then the environment map %s", p.c_str());
        ImGui::TextUnformatted(dialogs_.pending_drops.size() > 1 ? "Add them to the current scene, or replace the scene (with the first, adding the others)?"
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
            dialogs_.pending_drops.clear();
            dialogs_.pending_env_drops.clear();
            done = true;
        }
        if (done) {
            ImGui::CloseCurrentPopup();
            dialogs_.drop_dialog_open = false;
        }
        ImGui::EndPopup();
    }
}

void App::answer_drop(LoadJob::Mode mode) {
    for (size_t i = 0; i < dialogs_.pending_drops.size(); ++i)
        start_load(dialogs_.pending_drops[i], i == 0 ? mode : LoadJob::Mode::Import);
    for (const std::string& p : dialogs_.pending_env_drops) start_load(p, LoadJob::Mode::Environment);
    dialogs_.pending_drops.clear();
    dialogs_.pending_env_drops.clear();
}

void App::request_quit() {
    if (doc_ && doc_->dirty()) dialogs_.ask_quit = true;
    else quit_ = true;
}

// Scene files wait for the "add or replace" answer (one dialog for everything dropped together);
// environment maps dropped with them load after them (a replaced scene keeps the map), alone
// at once. Anything else is reported and ignored.
void App::on_drop(int count, const char** paths) {
    if (!dialogs_.ask_drop_mode && !dialogs_.drop_dialog_open) {
        dialogs_.pending_drops.clear();  // a new drop
        dialogs_.pending_env_drops.clear();
    }
    for (int i = 0; i < count; ++i) {
        std::string p = paths[i];
        if (has_ext(kEnvExts, p)) dialogs_.pending_env_drops.push_back(p);
        else if (has_ext(kSceneExts, p)) dialogs_.pending_drops.push_back(p);
        else message(p + ": not a scene (.gltf .glb .obj .json .scn) or environment map (.hdr .exr); ignored", true);
    }
    if (dialogs_.pending_drops.empty()) answer_drop(LoadJob::Mode::Import);  // only maps: no question
    else if (opt_.drop_answer == "add") answer_drop(LoadJob::Mode::Import);
    else if (opt_.drop_answer == "replace") answer_drop(LoadJob::Mode::Replace);
    else dialogs_.ask_drop_mode = true;
}

void App::run_startup_actions() {
    loads_.startup_done = true;
    if (!opt_.drop.empty()) {
        std::vector<const char*> paths;
        for (const std::string& p : opt_.drop) paths.push_back(p.c_str());
        on_drop(static_cast<int>(paths.size()), paths.data());
    }
}

void App::start_load(const std::string& path, LoadJob::Mode mode) {
    if (loads_.job) {
        loads_.queued.emplace_back(path, mode);
        message("queued " + path + " (after " + loads_.job->path + ")");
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
    loads_.job = std::move(job);
    message("loading " + path + " ...");
}

// Picks up a finished background load. A failed load leaves the current scene untouched.
void App::poll_load() {
    if (!loads_.job) return;
    std::optional<LoadJob>& job = loads_.job;
    auto ready = [](auto& f) { return f.valid() && f.wait_for(std::chrono::seconds(0)) == std::future_status::ready; };
    if (job->mode == LoadJob::Mode::Environment) {
        if (!ready(job->image)) return;
        ImageLoadResult r = job->image.get();
        if (!r.image) {
            message(job->path + ": " + r.error, true);
        } else {
            doc_->begin_edit("Environment map");
            SceneDesc& s = doc_->scene_for_edit();
            // A model's default daylight goes with its sun: the map lights the scene alone.
            if (has_default_model_lighting(s)) {
                s.sun.enabled = false;
                s.background.intensity = 1.0f;  // the default sky's 3x fill is not the map's scale
                message("the default sun is off: the environment map lights the scene at intensity 1 (Environment panel)");
            }
            r.image->name = job->path;
            s.background.kind = BackgroundDesc::Kind::Map;
            s.background.image = s.add_image(std::move(*r.image));
            s.background.path = job->path;
            if (s.background.color == Vec3(0.0f)) s.background.color = Vec3(1.0f);
            doc_->end_edit(ChangeKind::Lighting);
            message("environment map " + job->path);
        }
        job.reset();
        start_queued_load();
        return;
    }
    if (!ready(job->scene)) return;
    LoadedScene loaded = job->scene.get();
    LoadResult& r = loaded.result;
    // Notes too: "no lights: using a daylight sky" tells why the model looks as it does.
    for (const Diagnostic& d : r.diagnostics.all()) message(format_diagnostic(d), d.severity == Severity::Error);
    if (!r.scene) {
        message(job->path + ": not loaded; the current scene is unchanged", true);
        if (loads_.initial) exit_code_ = 1;  // `ptcr view BAD-FILE` fails like `ptcr render`
    } else if (job->mode == LoadJob::Mode::Import) {
        const std::string placed = fit_import(*r.scene);
        auto added = doc_->import_scene(std::move(*r.scene));
        message("imported " + std::to_string(added.size()) + " objects from " + job->path + placed);
    } else {
        const bool builtin = job->path.rfind("builtin:", 0) == 0;
        replace_document(std::move(*r.scene), builtin ? std::string() : job->path, std::move(loaded.render_copy));
        message("opened " + job->path);
    }
    loads_.initial = false;
    job.reset();
    start_queued_load();
}

void App::start_queued_load() {
    if (loads_.job || loads_.queued.empty()) return;
    auto [path, mode] = loads_.queued.front();
    loads_.queued.pop_front();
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
    if (auto e = save_render(*img.film, view_.disp, ".", &written)) message(*e, true);
    else message("screenshot: " + written);
}

}  // namespace ptcr::ui

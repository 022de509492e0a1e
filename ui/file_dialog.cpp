#include "ui/file_dialog.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

namespace ptcr::ui {

namespace fs = std::filesystem;

namespace {
std::string lower_ext(const fs::path& p) {
    std::string e = p.extension().string();
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}
}  // namespace

std::vector<DirEntry> list_directory(const std::string& dir, const std::vector<std::string>& extensions,
                                     std::string* error) {
    std::vector<DirEntry> out;
    std::error_code ec;
    fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
    if (ec) {
        if (error) *error = dir + ": " + ec.message();
        return out;
    }
    for (const fs::directory_entry& e : it) {
        std::string name = e.path().filename().string();
        if (name.empty() || name[0] == '.') continue;
        std::error_code ec2;
        bool is_dir = e.is_directory(ec2);
        if (!is_dir) {
            if (!extensions.empty() &&
                std::find(extensions.begin(), extensions.end(), lower_ext(e.path())) == extensions.end())
                continue;
        }
        DirEntry d{name, is_dir, 0};
        if (!is_dir) d.size = e.file_size(ec2);
        out.push_back(std::move(d));
    }
    std::sort(out.begin(), out.end(), [](const DirEntry& a, const DirEntry& b) {
        if (a.is_dir != b.is_dir) return a.is_dir;
        return a.name < b.name;
    });
    if (error) error->clear();
    return out;
}

void FileDialog::open(std::string title, std::vector<std::string> extensions, bool save,
                      const std::string& start_path) {
    title_ = std::move(title);
    extensions_ = std::move(extensions);
    save_ = save;
    open_ = true;
    need_popup_ = true;
    fs::path p = start_path.empty() ? fs::current_path() : fs::absolute(start_path);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
        dir_ = p.string();
        name_.clear();
    } else {
        dir_ = p.parent_path().string();
        name_ = save ? p.filename().string() : std::string();
    }
    refresh();
}

bool saves_in_place(const std::string& path) {
    if (path.empty()) return false;
    std::string e = fs::path(path).extension().string();
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e == ".json";
}

std::string save_as_default(const std::string& path) {
    if (path.empty()) return "scene.json";
    fs::path p(path);
    if (saves_in_place(path)) return path;
    return p.replace_extension(".json").string();
}

void FileDialog::refresh() {
    entries_ = list_directory(dir_, filter_ ? extensions_ : std::vector<std::string>{}, &error_);
}

std::optional<std::string> FileDialog::draw() {
    if (!open_) return std::nullopt;
    const std::string id = title_ + "##file_dialog";
    if (need_popup_) {
        ImGui::OpenPopup(id.c_str());
        need_popup_ = false;
    }
    std::optional<std::string> chosen;
    ImGui::SetNextWindowSize(ImVec2(640, 440), ImGuiCond_Appearing);
    bool keep = true;
    if (ImGui::BeginPopupModal(id.c_str(), &keep)) {
        if (ImGui::Button("Up")) {
            dir_ = fs::path(dir_).parent_path().string();
            refresh();
        }
        ImGui::SameLine();
        if (ImGui::Button("Home")) {
            if (const char* h = std::getenv("HOME")) dir_ = h;
            refresh();
        }
        ImGui::SameLine();
        if (ImGui::Checkbox("Filter", &filter_)) refresh();
        ImGui::SameLine();
        std::string exts;
        for (const auto& e : extensions_) exts += (exts.empty() ? "" : " ") + e;
        ImGui::TextDisabled("%s", exts.c_str());
        if (ImGui::InputText("Folder", &dir_, ImGuiInputTextFlags_EnterReturnsTrue)) refresh();
        if (!error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", error_.c_str());
        ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 2), true);
        std::string enter_dir;
        for (const DirEntry& e : entries_) {
            std::string label = e.is_dir ? "[" + e.name + "]" : e.name;
            bool selected = !e.is_dir && e.name == name_;
            if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
                if (e.is_dir) {
                    if (ImGui::IsMouseDoubleClicked(0)) enter_dir = e.name;
                } else {
                    name_ = e.name;
                    if (ImGui::IsMouseDoubleClicked(0)) chosen = (fs::path(dir_) / name_).string();
                }
            }
            if (!e.is_dir) {
                ImGui::SameLine(ImGui::GetWindowWidth() - 110);
                ImGui::TextDisabled("%.1f MB", static_cast<double>(e.size) / (1024.0 * 1024.0));
            }
        }
        ImGui::EndChild();
        if (!enter_dir.empty()) {
            dir_ = (fs::path(dir_) / enter_dir).string();
            refresh();
        }
        bool confirm = ImGui::InputText("File", &name_, ImGuiInputTextFlags_EnterReturnsTrue);
        ImGui::SameLine();
        confirm |= ImGui::Button(save_ ? "Save" : "Open");
        ImGui::SameLine();
        if (ImGui::Button("Cancel")) keep = false;
        if (confirm && !name_.empty()) {
            fs::path p(name_);
            chosen = (p.is_absolute() ? p : fs::path(dir_) / p).string();
        }
        if (chosen || !keep) {
            ImGui::CloseCurrentPopup();
            open_ = false;
        }
        ImGui::EndPopup();
    } else {
        open_ = false;
    }
    return chosen;
}

}  // namespace ptcr::ui

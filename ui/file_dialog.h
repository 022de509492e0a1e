#pragma once
// A small ImGui file browser for Open, Import, Save As and environment maps: a directory
// listing filtered by extension, a path text field, parent and home shortcuts.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ptcr::ui {

struct DirEntry {
    std::string name;
    bool is_dir = false;
    uintmax_t size = 0;
};

/// Directory entries of `dir` whose extension (lower case, with the dot) is in `extensions`
/// (all files when empty), directories first, then by name. Hidden entries are left out.
/// True when Save may write the document back to `path`: only native scenes (.json). A glTF,
/// OBJ or .scn file is only read, never overwritten with native JSON.
bool saves_in_place(const std::string& path);
/// The file Save As proposes: `path` with a .json extension ("scene.json" for none).
std::string save_as_default(const std::string& path);

std::vector<DirEntry> list_directory(const std::string& dir, const std::vector<std::string>& extensions,
                                     std::string* error);

class FileDialog {
public:
    void open(std::string title, std::vector<std::string> extensions, bool save,
              const std::string& start_path);
    bool is_open() const { return open_; }
    /// Draws the dialog while open; returns the chosen path once, when the user confirms.
    std::optional<std::string> draw();

private:
    void refresh();

    bool open_ = false, save_ = false, need_popup_ = false;
    std::string title_, dir_, name_, error_;
    std::vector<std::string> extensions_;
    std::vector<DirEntry> entries_;
    bool filter_ = true;
};

}  // namespace ptcr::ui

#pragma once
// The viewer's file state (used by ui/app_menu.cpp): background loads of scenes and
// environment maps with the queue behind them, and the dialogs (file browser, unsaved changes,
// "add or replace" for dropped scenes).
#include <deque>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/scene_loader.h"
#include "renderer/image/image_io.h"
#include "ui/file_dialog.h"

namespace ptcr::ui {

/// A loaded scene plus, for Replace, the copy the renderer bakes (made on the loading thread:
/// copying an 871k-triangle mesh takes a noticeable time).
struct LoadedScene {
    LoadResult result;
    std::shared_ptr<const SceneDesc> render_copy;
};

/// A background load (scene or environment map).
struct LoadJob {
    enum class Mode { Replace, Import, Environment };
    Mode mode = Mode::Replace;
    std::string path;
    std::future<LoadedScene> scene;
    std::future<ImageLoadResult> image;
};

/// One load at a time; the others wait in order behind it.
struct LoadState {
    std::optional<LoadJob> job;                                  ///< the running load
    std::deque<std::pair<std::string, LoadJob::Mode>> queued;    ///< behind `job`
    bool initial = false;       ///< `job` is the scene given on the command line
    bool startup_done = false;  ///< the command line's --drop files went through the drop handler
    bool select_done = false;   ///< --select applied (after the drops loaded)
    /// Nothing loading and nothing queued.
    bool idle() const { return !job && queued.empty(); }
};

/// The file browser and the modal questions.
struct DialogState {
    enum class Purpose { None, Open, Import, SaveAs, Environment };
    FileDialog file;
    Purpose purpose = Purpose::None;           ///< what the file browser's answer is for
    bool ask_quit = false;                     ///< open "Unsaved changes" next frame
    bool ask_drop_mode = false;                ///< open "Dropped scene" next frame
    bool drop_dialog_open = false;             ///< "Dropped scene" is showing
    std::vector<std::string> pending_drops;    ///< scene files waiting for "add or replace"
    std::vector<std::string> pending_env_drops;  ///< maps dropped with them (load after them)
    /// Opens the file browser for `p` (FileDialog::open's arguments).
    void browse(Purpose p, const char* title, const std::vector<std::string>& exts, bool save,
                const std::string& start) {
        purpose = p;
        file.open(title, exts, save, start);
    }
};

}  // namespace ptcr::ui

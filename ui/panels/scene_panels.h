#pragma once
// The viewer's scene panels (Dear ImGui). Each function draws one window for this frame and
// edits the document only through its edit steps (engine/editor/document.h), so every widget
// interaction is one undo step and the renderer sees live changes through Document::version().
// Call them between ImGui::NewFrame and ImGui::Render; `open` (optional) is the window's close
// button state. The caller places and sizes the windows (ImGui::SetNextWindowPos / Size before
// each call); the panels never override that.
#include "engine/editor/document.h"

namespace ptcr::ui {

/// Between the outline and the viewer: what the viewer tells it (inputs) and what the outline
/// asks the viewer to do (outputs: things the document does not own).
struct OutlineActions {
    // Inputs. With `view` set, "Add sphere / box / quad" place new primitives in front of it
    // (engine/editor/manipulate.h); otherwise in front of the scene's first camera.
    const CameraDesc* view = nullptr;
    double view_aspect = 0.0;  ///< width / height of the view (0 = the camera's own or 1)
    // Outputs.
    int view_camera = -1;          ///< double-clicked scene camera: look through it
    bool frame_selection = false;  ///< "Frame" in an object's context menu
};

/// Objects, lights, cameras, sky and fog as a tree. Click selects; checkbox toggles
/// visibility; right-click: rename, frame, duplicate, delete (lights and cameras: rename,
/// delete). Buttons add spheres, boxes and quads (each with its own new material).
void draw_outline_panel(Document& doc, bool* open = nullptr, OutlineActions* actions = nullptr);
/// The selected object: name, translate / rotate (XYZ Euler degrees) / scale decomposed from
/// and recomposed into its transform, material assignment, "New material", visibility.
void draw_inspector_panel(Document& doc, bool* open = nullptr);
/// Every parameter of the selected object's material, grouped in collapsing headers.
void draw_material_panel(Document& doc, bool* open = nullptr);
/// Punctual lights: add point / spot / directional, edit, delete.
void draw_lights_panel(Document& doc, bool* open = nullptr);
/// Background (constant / map / sky), sun and fog.
void draw_environment_panel(Document& doc, bool* open = nullptr);

}  // namespace ptcr::ui

# The viewer's panels: the scene panels (outline, inspector, material, lights, environment),
# Dear ImGui widgets over the editing model (engine/editor), and the viewer's own (render,
# statistics, camera, display, controls, messages) over the GL-free view state of
# ptcr_view_core. No GL, no GLFW: they only build ImGui draw lists, so tests can run them on a
# headless ImGui context. Included from ui/CMakeLists.txt after ptcr_ui exists.
add_library(ptcr_panels STATIC
  edit_widgets.cpp
  transform_widget.cpp
  outline_panel.cpp
  inspector_panel.cpp
  material_panel.cpp
  lights_panel.cpp
  environment_panel.cpp
  scene_layout.cpp
  render_panel.cpp
  stats_panel.cpp
  camera_panel.cpp
  display_panel.cpp
  help_panel.cpp
  messages_panel.cpp
)
target_include_directories(ptcr_panels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptcr_panels PUBLIC ptcr_editor ptcr_view_core PkgConfig::IMGUI PRIVATE ptcr_warnings)
target_link_libraries(ptcr_ui PUBLIC ptcr_panels)

# The scene panels (outline, inspector, material, lights, environment): Dear ImGui widgets over
# the editing model (engine/editor). No GL: they only build ImGui draw lists, so tests can run
# them on a headless ImGui context. Included from ui/CMakeLists.txt after ptcr_ui exists.
add_library(ptcr_panels STATIC
  edit_widgets.cpp
  transform_widget.cpp
  outline_panel.cpp
  inspector_panel.cpp
  material_panel.cpp
  lights_panel.cpp
  environment_panel.cpp
)
target_include_directories(ptcr_panels PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptcr_panels PUBLIC ptcr_editor PkgConfig::IMGUI PRIVATE ptcr_warnings)
target_link_libraries(ptcr_ui PUBLIC ptcr_panels)

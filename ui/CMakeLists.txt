# The viewer. ptcr_view_core is GL-free and ImGui-free (render control, camera control, the
# view state the panels edit, frame timing, messages) and always built, so its unit tests run
# without a display; ptcr_panels (ImGui panels, no GL) and ptcr_ui (window, GL display, App) need
# GLFW, libepoxy and Dear ImGui and are skipped, with a message, when they are missing.
add_library(ptcr_view_core STATIC
  render_controller.cpp
  render_worker.cpp
  denoise_worker.cpp
  camera_controller.cpp
  selection_mask.cpp
  thread_priority.cpp
  view_state.cpp
  frame_times.cpp
  message_log.cpp
)
target_link_libraries(ptcr_view_core PUBLIC ptcr_renderer PRIVATE ptcr_warnings)

set(PTCR_HAVE_VIEWER OFF PARENT_SCOPE)
if(NOT PTCR_VIEWER)
  return()
endif()
find_package(glfw3 QUIET)
pkg_check_modules(EPOXY QUIET IMPORTED_TARGET epoxy)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
if(NOT glfw3_FOUND OR NOT EPOXY_FOUND OR NOT IMGUI_FOUND)
  message(STATUS "Viewer disabled: needs libglfw3-dev, libepoxy-dev and libimgui-dev (glfw3 ${glfw3_FOUND}, epoxy ${EPOXY_FOUND}, imgui ${IMGUI_FOUND})")
  return()
endif()

# The shaders are embedded in the binary (a generated header of raw string literals), so the
# viewer runs from any directory. Editing a shader re-runs the configure step.
set(shader_dir ${PROJECT_SOURCE_DIR}/shaders)
set(PTCR_SHADER_DEFS "")
foreach(shader display.vert display.frag outline.frag)
  file(READ ${shader_dir}/${shader} src)
  string(MAKE_C_IDENTIFIER ${shader} ident)
  string(APPEND PTCR_SHADER_DEFS "inline constexpr const char* k_${ident} = R\"ptcr_glsl(${src})ptcr_glsl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${shader_dir}/${shader})
endforeach()
configure_file(shaders.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ui/shaders.h @ONLY)

add_library(ptcr_ui STATIC
  app.cpp
  app_input.cpp
  app_menu.cpp
  app_panels.cpp
  gl_display.cpp
  screenshot.cpp
  file_dialog.cpp
)
target_include_directories(ptcr_ui PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ptcr_ui PUBLIC ptcr_view_core ptcr_editor
  PRIVATE ptcr_warnings glfw PkgConfig::EPOXY PkgConfig::IMGUI PkgConfig::STB ${CMAKE_DL_LIBS})
# The panels: the scene panels (outline, inspector, material, lights, environment) and the
# viewer's own (render, statistics, camera, display, controls, messages).
add_subdirectory(panels)
set(PTCR_HAVE_VIEWER ON PARENT_SCOPE)

# Viewer tests (label "viewer"). The GL-free render and camera control run everywhere; the
# shader comparison and the screenshot test need the viewer build and run under xvfb-run
# (skipped, exit 77, when it is missing).
include(Catch)
add_executable(ptcr_viewer_tests ../main.cpp test_render_controller.cpp test_render_accuracy.cpp test_camera_controller.cpp test_selection_mask.cpp
               test_view_state.cpp)
target_link_libraries(ptcr_viewer_tests PRIVATE ptcr_view_core ptcr_editor Catch2::Catch2 ptcr_warnings)
catch_discover_tests(ptcr_viewer_tests PROPERTIES LABELS "viewer;unit")

if(PTCR_HAVE_VIEWER)
  find_package(glfw3 REQUIRED)
  pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
  add_executable(ptcr_viewer_gl_test test_gl_tonemap.cpp)
  target_link_libraries(ptcr_viewer_gl_test PRIVATE ptcr_ui glfw PkgConfig::EPOXY ptcr_warnings)
  add_test(NAME viewer.gl_tonemap_matches_cpu
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gl_test.sh $<TARGET_FILE:ptcr_viewer_gl_test>)
  set_tests_properties(viewer.gl_tonemap_matches_cpu PROPERTIES LABELS "viewer" SKIP_RETURN_CODE 77)

  add_executable(ptcr_png_check png_check.cpp)
  target_link_libraries(ptcr_png_check PRIVATE PkgConfig::STB)
  add_test(NAME viewer.screenshot
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/screenshot.sh $<TARGET_FILE:ptcr> $<TARGET_FILE:ptcr_png_check> builtin:cornell)
  set_tests_properties(viewer.screenshot PROPERTIES LABELS "viewer" SKIP_RETURN_CODE 77 TIMEOUT 90)
endif()

# `ptcr view` command-line checks (no display needed: they fail before a window opens).
set(expect ${PROJECT_SOURCE_DIR}/tests/cli/expect.sh)
function(ptcr_view_cli_test name code pattern)
  add_test(NAME viewer.cli_${name} COMMAND bash ${expect} ${code} "${pattern}" $<TARGET_FILE:ptcr> ${ARGN})
  set_tests_properties(viewer.cli_${name} PROPERTIES LABELS "viewer;cli")
endfunction()
ptcr_view_cli_test(help 0 "--exit-after" view --help)
ptcr_view_cli_test(bad_exit_after 2 "--exit-after must be" view --exit-after -3)
ptcr_view_cli_test(screenshot_needs_exit 2 "--screenshot needs --exit-after" view --screenshot x.png)
ptcr_view_cli_test(bad_size 2 "--width and --height" view --width 10)
if(PTCR_HAVE_VIEWER)
  # A scene that cannot be loaded fails like `ptcr render` (exit 1, the loader's message).
  add_test(NAME viewer.missing_scene
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gl_test.sh bash ${expect} 1 "no-such-scene.json: no such file"
                   $<TARGET_FILE:ptcr> view no-such-scene.json --exit-after 20)
  set_tests_properties(viewer.missing_scene PROPERTIES LABELS "viewer" SKIP_RETURN_CODE 77)
else()
  ptcr_view_cli_test(not_built 1 "built without the viewer" view)
endif()

if(PTCR_HAVE_VIEWER)
  add_executable(ptcr_viewer_ui_tests ../main.cpp test_viewer_files.cpp test_outline_view.cpp)
  target_link_libraries(ptcr_viewer_ui_tests PRIVATE ptcr_ui Catch2::Catch2 ptcr_warnings)
  catch_discover_tests(ptcr_viewer_ui_tests PROPERTIES LABELS "viewer;unit")
endif()

if(PTCR_HAVE_VIEWER)
  # Drag and drop (add, malformed, replace with a map) and the selection outline, under Xvfb.
  add_test(NAME viewer.drop_and_outline
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/drop.sh $<TARGET_FILE:ptcr> $<TARGET_FILE:ptcr_png_check>
                   ${PROJECT_SOURCE_DIR}/tests/data/gltf)
  set_tests_properties(viewer.drop_and_outline PROPERTIES LABELS "viewer" SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
if(PTCR_HAVE_VIEWER)
  # Ctrl+D, Ctrl+S, Ctrl+Z, Ctrl+S and Esc sent to the window (xdotool); the file follows.
  add_test(NAME viewer.save_keys
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/save_keys.sh $<TARGET_FILE:ptcr>
                   ${PROJECT_SOURCE_DIR}/assets/scenes/sky-spheres.json chrome)
  set_tests_properties(viewer.save_keys PROPERTIES LABELS "viewer" SKIP_RETURN_CODE 77 TIMEOUT 150)
endif()

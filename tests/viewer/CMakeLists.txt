# Viewer tests (label "viewer"). The GL-free render and camera control run everywhere; the
# shader comparison and the screenshot test need the viewer build and run under xvfb-run
# (skipped, exit 77, when it is missing).
include(Catch)
add_executable(ptcr_viewer_tests ../main.cpp test_render_controller.cpp test_camera_controller.cpp)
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

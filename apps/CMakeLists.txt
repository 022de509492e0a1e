add_executable(ptcr
  ptcr/main.cpp
  ptcr/cli_common.cpp
  ptcr/cmd_render.cpp
  ptcr/cmd_info.cpp
  ptcr/cmd_converge.cpp
  ptcr/converge_report.cpp
  ptcr/plot.cpp
  ptcr/render_lights.cpp
  ptcr/cmd_view.cpp
  ptcr/progress.cpp
  ptcr/cmd_bench.cpp
)
target_link_libraries(ptcr PRIVATE ptcr_bench ptcr_renderer PkgConfig::STB CLI11::CLI11 nlohmann_json::nlohmann_json ptcr_warnings)
target_compile_definitions(ptcr PRIVATE PTCR_VERSION="${PROJECT_VERSION}")
set_target_properties(ptcr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(PTCR_HAVE_VIEWER)
  target_link_libraries(ptcr PRIVATE ptcr_ui)
  target_compile_definitions(ptcr PRIVATE PTCR_HAVE_VIEWER=1)
endif()

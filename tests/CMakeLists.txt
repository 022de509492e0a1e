include(Catch)
# Test sources mirror the source folders (tests/renderer/geometry/ tests renderer/geometry/);
# the shared helpers (test_util.h, chi2.h, render_util.h) sit here at the top.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

# Fast suite: runs in the default `ctest` (and CI). Tag slow cases [slow] and put them in
# ptcr_slow_tests, which carries the ctest label "slow" (excluded by scripts/test.sh).
add_executable(ptcr_tests
  main.cpp
  renderer/geometry/test_bvh.cpp
  renderer/geometry/test_wide_bvh.cpp
  renderer/geometry/test_instances.cpp
  renderer/geometry/test_flatten.cpp
  renderer/geometry/test_geometry.cpp
  renderer/sampling/test_sampling.cpp
  renderer/sampling/test_sobol.cpp
  renderer/integrator/test_aov.cpp
  renderer/session/test_film.cpp
  renderer/session/test_denoise.cpp
  renderer/session/test_render.cpp
  renderer/session/test_leaks.cpp
  renderer/session/test_furnace.cpp
  renderer/image/test_image_io.cpp
  engine/test_scene.cpp
  engine/test_builtin_assets.cpp
  renderer/materials/test_bsdf.cpp
  renderer/materials/test_bsdf_tables.cpp
  renderer/media/test_media.cpp
)
target_link_libraries(ptcr_tests PRIVATE ptcr_renderer Catch2::Catch2 PkgConfig::STB ptcr_warnings)
catch_discover_tests(ptcr_tests PROPERTIES LABELS "unit")

# Module suites kept in their own executables so each builds and runs on its own; suite X
# builds ptcr_X_tests from the files in ptcr_X_sources.
set(ptcr_texture_sources
  renderer/materials/test_texture.cpp
  renderer/materials/test_texture_loading.cpp
  renderer/materials/test_material_eval.cpp)
set(ptcr_gltf_sources
  engine/loaders/test_gltf.cpp
  engine/loaders/test_gltf_materials.cpp
  engine/loaders/test_gltf_malformed.cpp)
set(ptcr_obj_sources
  engine/loaders/test_obj.cpp
  engine/loaders/test_obj_materials.cpp)
set(ptcr_scn_sources
  engine/loaders/test_scn.cpp)
set(ptcr_native_sources
  engine/loaders/test_native.cpp
  engine/loaders/test_native_diagnostics.cpp
  engine/loaders/test_native_models.cpp)
foreach(suite texture gltf obj scn native)
  add_executable(ptcr_${suite}_tests main.cpp ${ptcr_${suite}_sources})
  target_link_libraries(ptcr_${suite}_tests PRIVATE ptcr_renderer Catch2::Catch2 PkgConfig::STB nlohmann_json::nlohmann_json ptcr_warnings)
  target_compile_definitions(ptcr_${suite}_tests PRIVATE PTCR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  catch_discover_tests(ptcr_${suite}_tests PROPERTIES LABELS "unit")
endforeach()

# Lights, environment maps and the sky (docs/lights.md).
add_executable(ptcr_lights_tests main.cpp renderer/lights/test_lights_sampling.cpp renderer/lights/test_lights_render.cpp renderer/lights/test_lights_scene.cpp renderer/lights/test_light_tree.cpp)
target_link_libraries(ptcr_lights_tests PRIVATE ptcr_renderer Catch2::Catch2 PkgConfig::STB nlohmann_json::nlohmann_json ptcr_warnings)
target_compile_definitions(ptcr_lights_tests PRIVATE PTCR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
catch_discover_tests(ptcr_lights_tests PROPERTIES LABELS "unit")

# Accuracy against time: light strategies, noise estimate, denoiser, adaptive sampling.
add_executable(ptcr_accuracy_tests main.cpp renderer/session/test_accuracy.cpp)
target_link_libraries(ptcr_accuracy_tests PRIVATE ptcr_renderer Catch2::Catch2 ptcr_warnings)
catch_discover_tests(ptcr_accuracy_tests PROPERTIES LABELS "unit")

# Command-line contract: exit codes and messages of the real binary.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(ptcr_bin $<TARGET_FILE:ptcr>)
function(ptcr_cli_test name code pattern)
  add_test(NAME cli.${name} COMMAND bash ${expect} ${code} "${pattern}" ${ptcr_bin} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli")
endfunction()
ptcr_cli_test(help 0 "render" --help)
ptcr_cli_test(version 0 "ptcr [0-9]" --version)
ptcr_cli_test(render_help 0 "--spp" render --help)
ptcr_cli_test(scenes 0 "builtin:cornell" scenes)
ptcr_cli_test(scenes_media 0 "builtin:murky-glass" scenes)
ptcr_cli_test(info_media 0 "effects .*media" info builtin:fog-shafts)
ptcr_cli_test(info 0 "emissive_geometry" info builtin:cornell)
ptcr_cli_test(info_json 0 "\"triangles\": 36" info --json builtin:cornell)
ptcr_cli_test(missing_file 1 "error: .*no-such-scene.json: no such file" render no-such-scene.json -q)
ptcr_cli_test(unknown_builtin 1 "error: builtin:nope: unknown built-in scene" render builtin:nope -q)
ptcr_cli_test(directory 1 "error: .*: is a directory" render ${CMAKE_CURRENT_SOURCE_DIR} -q)
ptcr_cli_test(bad_spp_text 2 "spp" render builtin:cornell --spp abc)
ptcr_cli_test(bad_spp_zero 2 "--spp must be" render builtin:cornell --spp 0)
ptcr_cli_test(bad_spp_negative 2 "spp" render builtin:cornell --spp -4)
ptcr_cli_test(bad_width 2 "--width" render builtin:cornell --width 12px)
ptcr_cli_test(huge_width 2 "--width and --height" render builtin:cornell --width 100000)
ptcr_cli_test(bad_time 2 "--time" render builtin:cornell --time nan)
ptcr_cli_test(bad_background 2 "--background" render builtin:cornell --background 1,x,1)
ptcr_cli_test(bad_background_count 2 "--background" render builtin:cornell --background 1,1)
ptcr_cli_test(bad_camera 2 "no camera 'nope'" render builtin:cornell --camera nope)
ptcr_cli_test(bad_output_ext 2 "unknown output format" render builtin:cornell -o out.bmp)
ptcr_cli_test(unknown_option 2 "--frobnicate" render builtin:cornell --frobnicate)
ptcr_cli_test(unknown_command 2 "frobnicate" frobnicate)
ptcr_cli_test(gltf_scene_index 0 "objects" info --scene 0 ${CMAKE_CURRENT_SOURCE_DIR}/data/gltf/quad_camera_light.gltf)
ptcr_cli_test(gltf_scene_missing 1 "scene 7 does not exist" info --scene 7 ${CMAKE_CURRENT_SOURCE_DIR}/data/gltf/quad_camera_light.gltf)
ptcr_cli_test(gltf_scene_negative 2 "--scene" render --scene -1 builtin:cornell)
ptcr_cli_test(bad_sampler 2 "--sampler" render builtin:cornell --sampler halton)
ptcr_cli_test(unwritable_output 1 "error: /nonexistent-dir/x.png" render builtin:cornell --spp 1 --width 8 -q -o /nonexistent-dir/x.png)
# Lights (docs/lights.md): a missing map warns and renders; bad values are usage errors.
ptcr_cli_test(env_missing 0 "environment map '.*no-such-map.hdr'.*constant background" render builtin:furnace --env no-such-map.hdr --spp 1 --width 8 -o ${CMAKE_CURRENT_BINARY_DIR}/env_missing.png)
ptcr_cli_test(sky_render 0 "wrote .*sky.png" render builtin:furnace --sky --sun-elevation 20 --turbidity 4 --spp 1 --width 8 -o ${CMAKE_CURRENT_BINARY_DIR}/sky.png)
ptcr_cli_test(bad_turbidity 2 "--turbidity must be" render builtin:furnace --turbidity 50)
ptcr_cli_test(bad_sun_elevation 2 "--sun-elevation must be" render builtin:furnace --sun-elevation nan)
ptcr_cli_test(env_and_sky 2 "exclusive" render builtin:furnace --sky --env x.hdr)
add_test(NAME cli.env_default_lighting COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/env_default_lighting.sh ${ptcr_bin})
set_tests_properties(cli.env_default_lighting PROPERTIES LABELS "cli")
# Accuracy options (docs/accuracy-vs-time.md).
ptcr_cli_test(bad_light_strategy 2 "--light-strategy" render builtin:cornell --light-strategy foo)
ptcr_cli_test(bad_noise_target 2 "--noise-target" render builtin:cornell --noise-target -1)
ptcr_cli_test(converge_needs_out 2 "--out" converge builtin:cornell)
ptcr_cli_test(converge_reference_exclusive 2 "exclusive" converge builtin:cornell --out x --reference r.exr --reference-spp 8)
ptcr_cli_test(converge_missing_reference 1 "error: .*no-such-ref.exr" converge builtin:cornell -q --out ${CMAKE_CURRENT_BINARY_DIR}/conv --reference no-such-ref.exr)
# A real render through the CLI, all three formats, with statistics.
add_test(NAME cli.render_outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/render_outputs.sh ${ptcr_bin})
set_tests_properties(cli.render_outputs PROPERTIES LABELS "cli")
# ptcr converge on a tiny image, --denoise and --noise-target (docs/accuracy-vs-time.md).
add_test(NAME cli.accuracy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/accuracy.sh ${ptcr_bin})
set_tests_properties(cli.accuracy PROPERTIES LABELS "cli")

add_executable(ptcr_slow_tests slow/test_slow.cpp)
target_link_libraries(ptcr_slow_tests PRIVATE ptcr_renderer Catch2::Catch2 ptcr_warnings)
catch_discover_tests(ptcr_slow_tests PROPERTIES LABELS "slow")

# The viewer's editing model (engine/editor): GL-free, runs in the default suite.
add_executable(ptcr_editor_tests main.cpp engine/editor/test_editor.cpp engine/editor/test_editor_io.cpp engine/editor/test_editor_manipulate.cpp)
target_link_libraries(ptcr_editor_tests PRIVATE ptcr_editor ptcr_renderer Catch2::Catch2 ptcr_warnings)
catch_discover_tests(ptcr_editor_tests PROPERTIES LABELS "unit")
if(TARGET ptcr_panels)  # the scene and view panels on a headless ImGui context (no display needed)
  add_executable(ptcr_editor_panel_tests main.cpp engine/editor/test_editor_panels.cpp ui/test_view_panels.cpp)
  target_link_libraries(ptcr_editor_panel_tests PRIVATE ptcr_panels Catch2::Catch2 ptcr_warnings)
  catch_discover_tests(ptcr_editor_panel_tests PROPERTIES LABELS "unit")
endif()

# The size rules of docs/architecture.md: files <= 600 lines, functions <= 120 lines outside
# tests (scripts/check-sizes.sh; skipped, exit 77, without Universal Ctags).
add_test(NAME lint.sizes COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-sizes.sh)
set_tests_properties(lint.sizes PROPERTIES LABELS "lint" SKIP_RETURN_CODE 77)

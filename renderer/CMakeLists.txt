# One folder per concept (docs/architecture.md).
add_library(ptcr_renderer STATIC
  # geometry/
  geometry/bvh.cpp
  geometry/bvh_spatial.cpp
  geometry/mesh_geometry.cpp
  geometry/scene_geometry.cpp
  geometry/scene_geometry_bake.cpp
  geometry/sphere.cpp
  geometry/triangle.cpp
  geometry/wide_bvh.cpp
  # materials/
  materials/bsdf_tables.cpp
  materials/bsdf_tables_data.cpp
  materials/dielectric_tables.cpp
  materials/dielectric_tables_data.cpp
  materials/lobes.cpp
  materials/material_eval.cpp
  materials/pbr_bsdf.cpp
  materials/texture.cpp
  # lights/
  lights/area_lights.cpp
  lights/environment.cpp
  lights/light_tree.cpp
  lights/lights.cpp
  lights/punctual.cpp
  lights/scene_lighting.cpp
  lights/sky.cpp
  lights/sun.cpp
  # media/
  media/medium.cpp
  media/phase.cpp
  # sampling/
  sampling/distribution2d.cpp
  sampling/sampling.cpp
  # integrator/
  integrator/aov.cpp
  integrator/camera.cpp
  integrator/integrator.cpp
  # scene/
  scene/render_scene.cpp
  scene/render_origin.cpp
  # session/
  session/adaptive.cpp
  session/denoise.cpp
  session/error_metrics.cpp
  session/film.cpp
  session/render_session.cpp
  # image/
  image/image_io.cpp
  image/tonemap.cpp
)
# The SIMD triangle test reproduces the scalar one bit for bit: no fused multiply-adds in either.
set_source_files_properties(geometry/triangle.cpp geometry/wide_bvh.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The denoiser's inner loop vectorizes only when GCC may ignore floating-point exception flags
# (results are unchanged; nothing reads the flags).
set_source_files_properties(session/denoise.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
target_link_libraries(ptcr_renderer
  PUBLIC ptcr_engine OpenMP::OpenMP_CXX Threads::Threads
  PRIVATE ptcr_warnings PkgConfig::STB tinyexr::tinyexr)

# Writes materials/bsdf_tables_data.cpp and dielectric_tables_data.cpp (scripts/gen-bsdf-tables.sh).
add_executable(ptcr_gen_bsdf_tables tools/gen_bsdf_tables.cpp)
target_link_libraries(ptcr_gen_bsdf_tables PRIVATE ptcr_renderer ptcr_warnings)
set_target_properties(ptcr_gen_bsdf_tables PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

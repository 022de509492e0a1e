add_library(ptcr_renderer STATIC
  adaptive.cpp
  aov.cpp
  bsdf_tables.cpp
  bvh.cpp
  bvh_spatial.cpp
  camera.cpp
  denoise.cpp
  distribution2d.cpp
  environment.cpp
  error_metrics.cpp
  film.cpp
  image_io.cpp
  integrator.cpp
  light_tree.cpp
  lights.cpp
  lobes.cpp
  material_eval.cpp
  medium.cpp
  pbr_bsdf.cpp
  punctual.cpp
  phase.cpp
  mesh_geometry.cpp
  render_scene.cpp
  render_session.cpp
  sampling.cpp
  scene_lighting.cpp
  sky.cpp
  sphere.cpp
  sun.cpp
  texture.cpp
  tonemap.cpp
  triangle.cpp
  wide_bvh.cpp
)
# The SIMD triangle test reproduces the scalar one bit for bit: no fused multiply-adds in either.
set_source_files_properties(triangle.cpp wide_bvh.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(ptcr_renderer
  PUBLIC ptcr_engine OpenMP::OpenMP_CXX Threads::Threads
  PRIVATE ptcr_warnings PkgConfig::STB tinyexr::tinyexr)

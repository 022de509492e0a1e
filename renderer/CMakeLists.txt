add_library(ptcr_renderer STATIC
  bsdf_tables.cpp
  bvh.cpp
  camera.cpp
  film.cpp
  image_io.cpp
  integrator.cpp
  lights.cpp
  lobes.cpp
  material_eval.cpp
  medium.cpp
  pbr_bsdf.cpp
  phase.cpp
  render_scene.cpp
  render_session.cpp
  sampling.cpp
  sphere.cpp
  texture.cpp
  tonemap.cpp
  triangle.cpp
)
target_link_libraries(ptcr_renderer
  PUBLIC ptcr_engine OpenMP::OpenMP_CXX Threads::Threads
  PRIVATE ptcr_warnings PkgConfig::STB tinyexr::tinyexr)

add_library(ptcr_engine STATIC
  math.cpp
  diagnostics.cpp
  scene_desc.cpp
  background.cpp
  mesh_shapes.cpp
  builtin_scenes.cpp
  builtin_media_scenes.cpp
  builtin_seed_scenes.cpp
  procedural.cpp
  scene_loader.cpp
  image.cpp
  loaders/gltf_loader.cpp
  loaders/gltf_accessor.cpp
  loaders/gltf_material.cpp
  loaders/gltf_mesh.cpp
  loaders/gltf_scene.cpp
  loaders/obj_loader.cpp
  loaders/obj_diagnostics.cpp
  loaders/obj_material.cpp
  loaders/obj_mesh.cpp
  loaders/obj_mtl.cpp
  loaders/obj_scan.cpp
  loaders/obj_text.cpp
  loaders/obj_textures.cpp
  loaders/native_scene.cpp
  loaders/native_base64.cpp
  loaders/native_environment.cpp
  loaders/native_json.cpp
  loaders/native_materials.cpp
  loaders/native_objects.cpp
  loaders/native_writer.cpp
  loaders/scn_loader.cpp
  loaders/scn_materials.cpp
  loaders/scn_objects.cpp
  loaders/scn_settings.cpp
  loaders/scn_tokenizer.cpp
  loaders/text_util.cpp
)
target_include_directories(ptcr_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptcr_engine PUBLIC glm::glm ptcr_options
  PRIVATE ptcr_warnings PkgConfig::STB tinyexr::tinyexr TinyGLTF::TinyGLTF tinyobjloader::tinyobjloader
          nlohmann_json::nlohmann_json)
target_compile_definitions(ptcr_engine PRIVATE PTCR_GLTF_SPLIT_SOURCES)
add_subdirectory(editor)

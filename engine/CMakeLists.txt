add_library(ptcr_engine STATIC
  math.cpp
  diagnostics.cpp
  scene_desc.cpp
  background.cpp
  mesh_shapes.cpp
  builtin_scenes.cpp
  builtin_seed_scenes.cpp
  procedural.cpp
  scene_loader.cpp
  memory_budget.cpp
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

# The built-in scenes that are data (assets/scenes/*.json, docs/scenes.md) are embedded in the
# binary (a generated header of raw string literals), so builtin:NAME works from any directory.
# A new scene file is added to this list (and to the table in builtin_scenes.cpp); editing one
# re-runs the configure step.
set(scene_asset_names
  cornell
  fog-shafts
  furnace
  furnace-half
  materials
  murky-glass
  seed-cornell-spheres
  seed-nested
  seed-rgb-shafts
  seed-sphere-chart
  seed-sun-slit
  sky-spheres
)
set(scene_assets "")
foreach(name ${scene_asset_names})
  list(APPEND scene_assets ${PROJECT_SOURCE_DIR}/assets/scenes/${name}.json)
endforeach()
set(PTCR_SCENE_ASSET_DEFS "")
set(PTCR_SCENE_ASSET_LIST "")
set(scene_idents "")
foreach(file ${scene_assets})
  get_filename_component(name ${file} NAME_WLE)
  string(MAKE_C_IDENTIFIER ${name} ident)
  if(ident IN_LIST scene_idents)
    message(FATAL_ERROR "${file}: another scene file has the C++ name k_${ident}: rename one")
  endif()
  list(APPEND scene_idents ${ident})
  file(READ ${file} src)
  string(FIND "${src}" ")ptcr_json\"" collision)
  if(NOT collision EQUAL -1)
    message(FATAL_ERROR "${file} contains the raw-string delimiter )ptcr_json\" and cannot be embedded")
  endif()
  string(APPEND PTCR_SCENE_ASSET_DEFS "inline constexpr std::string_view k_${ident} = R\"ptcr_json(${src})ptcr_json\";\n")
  string(APPEND PTCR_SCENE_ASSET_LIST "    {\"${name}\", k_${ident}},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endforeach()
configure_file(builtin_assets.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/engine/builtin_assets.h @ONLY)
target_include_directories(ptcr_engine PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_subdirectory(editor)

# One static library per layer, each linking only the layers below it (issue 16):
#   core → surface → bump → texture → raster → scene
# and `wrinkle::wrinkle`, the whole library, for users. tests/check_links.sh checks the
# object files: no layer uses a symbol defined by a layer above it.
set(wrinkle_layers core surface bump texture raster scene CACHE INTERNAL "the layers, bottom up")

# wrinkle_layer(NAME SOURCES … [LINK …]): the layer's library, wrinkle_<NAME> (wrinkle::<NAME>).
function(wrinkle_layer name)
  cmake_parse_arguments(arg "" "" "SOURCES;LINK" ${ARGN})
  add_library(wrinkle_${name} ${arg_SOURCES})  # static unless BUILD_SHARED_LIBS
  add_library(wrinkle::${name} ALIAS wrinkle_${name})
  set_target_properties(wrinkle_${name} PROPERTIES EXPORT_NAME ${name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  if(BUILD_SHARED_LIBS)  # a shared layer must resolve every symbol from itself and below
    target_link_options(wrinkle_${name} PRIVATE -Wl,--no-undefined)
  endif()
  target_link_libraries(wrinkle_${name} PRIVATE $<BUILD_INTERFACE:wrinkle_flags> ${arg_LINK})
endfunction()

wrinkle_layer(core
  SOURCES core/simd_math.cpp core/simd/sincos_sse2.cpp core/simd/sincos_avx2.cpp
          core/simd/sincos_avx512.cpp core/limits.cpp core/file.cpp core/version.cpp
          core/threads.cpp core/memory.cpp
  LINK PkgConfig::SLEEF OpenMP::OpenMP_CXX)
# Each sincos kernel is compiled for its own instruction set; simd_math.cpp picks one at run time.
set_source_files_properties(core/simd/sincos_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(core/simd/sincos_avx512.cpp PROPERTIES COMPILE_OPTIONS -mavx512f)
target_include_directories(wrinkle_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wrinkle_core PUBLIC cxx_std_20)
target_link_libraries(wrinkle_core PUBLIC Eigen3::Eigen)
set_source_files_properties(core/version.cpp PROPERTIES
  COMPILE_DEFINITIONS WRINKLE_VERSION="${PROJECT_VERSION}")

wrinkle_layer(surface
  SOURCES surface/surface.cpp surface/frame.cpp surface/analytic.cpp surface/mesh_io.cpp
          surface/mesh.cpp surface/openmesh_io.cpp surface/subdivision.cpp
  LINK OpenSubdiv::osdCPU OpenMeshCore OpenMP::OpenMP_CXX)
target_link_libraries(wrinkle_surface PUBLIC wrinkle_core)
# GCC 12 false positive inside OpenMesh's PropertyT<T>::push_back (seen at RelWithDebInfo).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(surface/openmesh_io.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

wrinkle_layer(bump
  SOURCES bump/displacement.cpp bump/procedural.cpp bump/normals.cpp bump/normal_spread.cpp
          bump/accuracy.cpp
          bump/texture_space.cpp bump/surface_set.cpp bump/tessellate.cpp
  LINK nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_link_libraries(wrinkle_bump PUBLIC wrinkle_surface)

wrinkle_layer(texture
  SOURCES texture/image.cpp texture/png_encode.cpp texture/sampler.cpp texture/height_map.cpp texture/solid.cpp
          texture/normal_map.cpp texture/tangents.cpp texture/atlas_bake.cpp
  LINK PkgConfig::SPNG ZLIB::ZLIB OpenEXR::OpenEXR OpenMP::OpenMP_CXX)
target_link_libraries(wrinkle_texture PUBLIC wrinkle_bump)

wrinkle_layer(raster
  SOURCES raster/blend.cpp raster/camera.cpp raster/environment.cpp raster/lighting.cpp
          raster/rasterizer.cpp raster/renderer.cpp raster/render_geometry.cpp
          raster/render_reflection.cpp raster/render_setup.cpp raster/render_tile.cpp
          raster/render_shadow.cpp
          raster/render_shade.cpp raster/render_translucency.cpp
  LINK OpenMP::OpenMP_CXX)
target_link_libraries(wrinkle_raster PUBLIC wrinkle_texture)

wrinkle_layer(scene
  SOURCES scene/spec.cpp scene/scene.cpp scene/gltf.cpp scene/gltf_write.cpp scene/mtl.cpp
  LINK nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
target_link_libraries(wrinkle_scene PUBLIC wrinkle_raster)

# The whole library: what users (and apps/, python/, tests/) link.
add_library(wrinkle INTERFACE)
add_library(wrinkle::wrinkle ALIAS wrinkle)
target_link_libraries(wrinkle INTERFACE wrinkle_scene)

add_library(wrinkle
  core/simd_math.cpp
  core/limits.cpp
  core/file.cpp
  surface/surface.cpp
  surface/frame.cpp
  surface/analytic.cpp
  surface/mesh_io.cpp
  surface/openmesh_io.cpp
  surface/subdivision.cpp
  bump/displacement.cpp
  bump/procedural.cpp
  bump/normals.cpp
  bump/accuracy.cpp
  bump/texture_space.cpp
  bump/surface_set.cpp
  bump/tessellate.cpp
  scene/spec.cpp
  scene/scene.cpp
  texture/image.cpp
  texture/sampler.cpp
  texture/height_map.cpp
  texture/solid.cpp
  texture/normal_map.cpp
  texture/tangents.cpp
  raster/blend.cpp
  raster/camera.cpp
  raster/environment.cpp
  raster/lighting.cpp
  raster/rasterizer.cpp
  raster/renderer.cpp)
add_library(wrinkle::wrinkle ALIAS wrinkle)
target_include_directories(wrinkle PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(wrinkle PUBLIC cxx_std_20)
target_link_libraries(wrinkle
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::SLEEF OpenSubdiv::osdCPU OpenMeshCore PkgConfig::SPNG OpenEXR::OpenEXR OpenMP::OpenMP_CXX $<BUILD_INTERFACE:wrinkle_flags>)
set_target_properties(wrinkle PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# GCC 12 false positive inside OpenMesh's PropertyT<T>::push_back (seen at RelWithDebInfo).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(surface/openmesh_io.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

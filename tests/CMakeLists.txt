find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(wrinkle_tests
  test_common.hpp
  core/test_autodiff.cpp
  core/test_file.cpp
  core/test_memory.cpp
  core/test_names.cpp
  core/test_simd_math.cpp
  surface/test_analytic.cpp
  surface/test_frame.cpp
  surface/test_mesh.cpp
  surface/test_mesh_io.cpp
  surface/test_subdivision.cpp
  bump/test_displacement.cpp
  bump/test_normals.cpp
  bump/test_accuracy.cpp
  bump/test_robustness.cpp
  bump/test_gradient_moments.cpp
  scene/test_gltf.cpp
  scene/test_gltf_export.cpp
  scene/test_gltf_scene.cpp
  scene/test_obj_mtl.cpp
  scene/test_spec.cpp
  bump/test_tessellate.cpp
  texture/test_image.cpp
  texture/test_png_encode.cpp
  texture/test_sampler.cpp
  texture/test_height_map.cpp
  texture/test_solid.cpp
  texture/test_normal_map.cpp
  texture/test_atlas_bake.cpp
  texture/test_parallel.cpp
  texture/test_tangents.cpp
  raster/test_blend.cpp
  raster/test_rasterizer.cpp
  raster/test_renderer.cpp
  raster/test_msaa.cpp
  raster/test_shadows.cpp
  raster/test_shadow_kernels.cpp
  raster/test_specular_aa.cpp
  raster/test_environment.cpp
  raster/test_conventions.cpp)
target_include_directories(wrinkle_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(wrinkle_tests PRIVATE WRINKLE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# OpenEXR directly too: one test writes an EXR header no wrinkle writer would produce.
target_link_libraries(wrinkle_tests PRIVATE wrinkle::wrinkle Catch2::Catch2WithMain OpenEXR::OpenEXR
                      TinyGLTF::TinyGLTF ZLIB::ZLIB wrinkle_flags)
# catch_discover_tests splits names at ';' — a test named "a; b" would be registered as "a",
# match nothing and pass without running. Refuse such names at configure time.
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS test_sources)
  file(STRINGS ${src} bad_names REGEX "TEST_CASE\\(\"[^\"]*;")
  if(bad_names)
    message(FATAL_ERROR "${src}: a TEST_CASE name contains ';', which CTest cannot run: ${bad_names}")
  endif()
endforeach()
# Tests tagged [slow] (the longest under the sanitizers, 12-150 s) get a COST, so that
# `ctest -j` starts them first: on a clean tree ctest has no timings of its own and would run
# them in declaration order, the longest last and alone on one core.
# Under the sanitizers the orbit ([orbit]) is left out: it renders the table test's code paths
# (footprint at 1 spp, the 16 x 16 reference) 30 times over, and took 244-300 s there, the
# longest test of the run by 2.5x; the Release suite runs it.
if(WRINKLE_SANITIZE)
  catch_discover_tests(wrinkle_tests TEST_SPEC "[slow]~[orbit]" PROPERTIES COST 100)
else()
  catch_discover_tests(wrinkle_tests TEST_SPEC "[slow]" PROPERTIES COST 100)
endif()
catch_discover_tests(wrinkle_tests TEST_SPEC "~[slow]")

if(TARGET wrinkle_cli)
  add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:wrinkle_cli>)
  set_tests_properties(cli PROPERTIES COST 50)
endif()

# The renderer against Mesa's llvmpipe (issue 19): MSAA and the sRGB framebuffer drawn by GL
# through a surfaceless EGL context (scripts/setup installs the driver). Not in the sanitized
# build: llvmpipe's JIT code is not instrumented.
find_package(OpenGL COMPONENTS OpenGL EGL)
if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND AND NOT WRINKLE_SANITIZE AND NOT WRINKLE_FUZZ)
  add_executable(gl_agreement gl/gl_agreement.cpp)
  target_link_libraries(gl_agreement PRIVATE wrinkle::wrinkle OpenGL::OpenGL OpenGL::EGL
                        nlohmann_json::nlohmann_json wrinkle_flags)
  add_test(NAME llvmpipe_agreement
           COMMAND gl_agreement ${PROJECT_SOURCE_DIR}/bench/scenes/torus_bump.json)
elseif(NOT WRINKLE_SANITIZE AND NOT WRINKLE_FUZZ)
  message(WARNING "OpenGL/EGL not found: the llvmpipe agreement test is not built (scripts/setup)")
endif()

add_test(NAME layers_include_downward COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layers_check_catches_upward_include
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_planted.sh ${PROJECT_SOURCE_DIR})
# The same for links: every layer library uses only symbols of its own layer or below.
set(layer_libraries)
foreach(layer IN LISTS wrinkle_layers)
  list(APPEND layer_libraries ${layer}=$<TARGET_FILE:wrinkle_${layer}>)
endforeach()
add_test(NAME layers_link_downward COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_links.sh ${layer_libraries})
if(NOT BUILD_SHARED_LIBS)
  add_library(planted_upward_use OBJECT planted_upward_use.cpp)
  target_link_libraries(planted_upward_use PRIVATE wrinkle::texture wrinkle_flags)
  add_test(NAME layers_check_catches_upward_link
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_links_planted.sh
                   $<TARGET_OBJECTS:planted_upward_use> ${layer_libraries})
endif()
add_test(NAME clang_format_clean COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
add_test(NAME docs_self_contained COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.sh ${PROJECT_SOURCE_DIR})
add_test(NAME umbrella_header_complete
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_umbrella.sh ${CMAKE_CXX_COMPILER}
                 ${PROJECT_SOURCE_DIR}/include
                 "$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>"
         COMMAND_EXPAND_LISTS)

option(WRINKLE_TEST_INSTALL "Test install + find_package(wrinkle) from a consumer project" ON)
if(WRINKLE_TEST_INSTALL)
  add_test(NAME install_consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/test_install.sh
                   ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
  # Install after a build of only the CLI (what scripts/demo builds) runs in scripts/test, which
  # builds the CLI first: a test here would need a third build of the library.
endif()
# Every error wrinkle throws is of the wrinkle::Error family (core/error.hpp): no std:: exception
# is thrown by src/ or include/.
add_test(NAME errors_in_wrinkle_family
         COMMAND bash -c "! grep -rnE 'throw std::[a-z_]+' ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include")

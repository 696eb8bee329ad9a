# The README's 10-line example, built and run by the suite so that it stays true.
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example PRIVATE wrinkle::wrinkle wrinkle_flags)
if(WRINKLE_BUILD_TESTS)
  add_test(NAME readme_example COMMAND readme_example)
  set_tests_properties(readme_example PROPERTIES PASS_REGULAR_EXPRESSION "^error [0-9.e+-]+ rad, bound [0-9.e+-]+ rad")
  add_test(NAME readme_example_matches_readme
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_readme.sh ${PROJECT_SOURCE_DIR}/README.md
                   ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cpp $<TARGET_FILE:readme_example>)
endif()

# The gallery (examples/gallery/NN_name.cpp): each program renders one idea of the seed into
# out/gallery and checks what its images must show; the suite runs each small with --check.
file(GLOB gallery_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gallery/*.cpp)
set(gallery_pch "")
foreach(src IN LISTS gallery_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE wrinkle::wrinkle wrinkle_flags)
  # One precompiled gallery.hpp (all of wrinkle.hpp, Eigen) shared by every example: the gallery
  # builds in a fraction of the time (scripts/demo has 5 minutes, build included).
  if(gallery_pch STREQUAL "")
    target_precompile_headers(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/gallery.hpp)
    set(gallery_pch ${name})
  else()
    target_precompile_headers(${name} REUSE_FROM ${gallery_pch})
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/gallery/bin)
  if(WRINKLE_BUILD_TESTS)
    add_test(NAME gallery_${name} COMMAND ${name} --size 96 --check --out ${PROJECT_BINARY_DIR}/gallery/out
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endforeach()

# Every scene under examples/scenes renders (small) through the command line.
if(WRINKLE_BUILD_TESTS AND TARGET wrinkle_cli)
  file(GLOB example_scenes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.json)
  foreach(scene IN LISTS example_scenes)
    get_filename_component(name ${scene} NAME_WE)
    add_test(NAME scene_${name} COMMAND wrinkle_cli render ${scene} --width 64 --height 64
             -o ${PROJECT_BINARY_DIR}/gallery/scene_${name}.png)
  endforeach()
endif()

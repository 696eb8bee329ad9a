# The README's 10-line example, built and run by the suite so that it stays true.
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example PRIVATE wrinkle::wrinkle wrinkle_flags)
if(WRINKLE_BUILD_TESTS)
  add_test(NAME readme_example COMMAND readme_example)
  set_tests_properties(readme_example PROPERTIES PASS_REGULAR_EXPRESSION "^error [0-9.e+-]+ rad, bound [0-9.e+-]+ rad")
  add_test(NAME readme_example_matches_readme
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_readme.sh ${PROJECT_SOURCE_DIR}/README.md
                   ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.cpp)
endif()

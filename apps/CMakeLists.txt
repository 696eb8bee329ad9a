find_package(CLI11 REQUIRED)
# main in wrinkle.cpp; each subcommand, with its options, in commands/<name>.cpp.
add_executable(wrinkle_cli wrinkle.cpp commands/eval.cpp commands/accuracy.cpp
               commands/tessellate.cpp commands/bake.cpp commands/composite.cpp
               commands/average.cpp commands/render.cpp commands/export.cpp)
# One translation unit (a unity build): CLI11 is header-only, and each of the nine files
# compiled its parser code again. Release on 2 cores: 122 s of compiler time in a clean build, 17 s as one unit.
# Each command keeps its own names in a namespace <name>_command, so the files can share a unit.
set_target_properties(wrinkle_cli PROPERTIES OUTPUT_NAME wrinkle UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(wrinkle_cli PRIVATE wrinkle::wrinkle CLI11::CLI11 wrinkle_flags)
# OPTIONAL, as for the Python module: install works after a build of any of the targets.
install(TARGETS wrinkle_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} OPTIONAL)
install(CODE "if(NOT EXISTS \"$<TARGET_FILE:wrinkle_cli>\")
  message(STATUS \"wrinkle: the command line was not built (cmake --build <dir> --target wrinkle_cli); not installed\")
endif()")

# The Python module `wrinkle` (pybind11), built against Debian's /usr/bin/python3.
add_library(wrinkle_python MODULE module.cpp convert.cpp geometry.cpp images.cpp render.cpp
  assets.cpp)
target_link_libraries(wrinkle_python PRIVATE pybind11::module wrinkle::wrinkle OpenMP::OpenMP_CXX wrinkle_flags)
pybind11_extension(wrinkle_python)
set_target_properties(wrinkle_python PROPERTIES
  OUTPUT_NAME wrinkle
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden)
# pybind11's headers trip -Wshadow/-Wconversion; they are not ours to fix.
target_compile_options(wrinkle_python PRIVATE -Wno-shadow -Wno-conversion)

set(WRINKLE_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    CACHE STRING "Where cmake --install puts the Python module (relative to the prefix)")
# OPTIONAL: `cmake --install` works after any build, including one of only some targets
# (scripts/demo builds the CLI and the gallery); a module that was not built is reported.
install(TARGETS wrinkle_python LIBRARY DESTINATION ${WRINKLE_PYTHON_INSTALL_DIR} OPTIONAL)
install(CODE "if(NOT EXISTS \"$<TARGET_FILE:wrinkle_python>\")
  message(STATUS \"wrinkle: the Python module was not built (cmake --build <dir> --target wrinkle_python); not installed\")
endif()")

if(WRINKLE_BUILD_TESTS)
  set(py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  if(TARGET wrinkle_cli)
    add_test(NAME python_module COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_wrinkle.py)
    set_tests_properties(python_module PROPERTIES ENVIRONMENT "${py_env};WRINKLE_CLI=$<TARGET_FILE:wrinkle_cli>")
  endif()
  # Every notebook is executed; a cell that raises (an assertion on a key number) fails it.
  # Outputs go to the build tree: the committed notebooks stay without outputs.
  file(GLOB notebooks CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/notebooks/*.ipynb)
  foreach(nb IN LISTS notebooks)
    get_filename_component(name ${nb} NAME_WE)
    add_test(NAME notebook_${name}
             COMMAND ${Python_EXECUTABLE} -m nbconvert --to notebook --execute
                     --ExecutePreprocessor.timeout=600 --output-dir ${PROJECT_BINARY_DIR}/notebooks ${nb})
    set_tests_properties(notebook_${name} PROPERTIES ENVIRONMENT "${py_env}" COST 50)  # first
  endforeach()
endif()

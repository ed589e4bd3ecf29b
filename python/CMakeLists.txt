# The Python module drlf (pybind11 + NumPy): a compiled core, drlf/_drlf, over the same library
# targets as the command line, and the pure-Python package beside it (drlf/__init__.py, batch.py,
# the .pyi stubs). The build tree is importable as it stands: PYTHONPATH=build/python.
find_package(pybind11 2.6 CONFIG REQUIRED)

set(DRLF_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/drlf)
pybind11_add_module(drlf_python MODULE
  src/module.cc
  src/common.cc
  src/lightfield.cc
  src/arrays.cc
  src/colour.cc
  src/view.cc
  src/analysis.cc
  src/rayspace.cc
  src/integral.cc
  src/capture.cc)
set_target_properties(drlf_python PROPERTIES
  OUTPUT_NAME _drlf
  LIBRARY_OUTPUT_DIRECTORY ${DRLF_PYTHON_DIR})
target_link_libraries(drlf_python PRIVATE drlf::view drlf::render drlf::render_gl drlf::analysis
  drlf::rayspace drlf::integral drlf::capture drlf::synth)
target_compile_options(drlf_python PRIVATE ${DRLF_WARNINGS})
target_compile_definitions(drlf_python PRIVATE DRLF_VERSION="${PROJECT_VERSION}")

# The pure-Python files, copied into the build tree (configure_file re-copies when they change).
set(DRLF_PYTHON_FILES __init__.py __main__.py _signatures.py batch.py __init__.pyi _drlf.pyi batch.pyi py.typed)
foreach(f IN LISTS DRLF_PYTHON_FILES)
  configure_file(drlf/${f} ${DRLF_PYTHON_DIR}/${f} COPYONLY)
endforeach()

# cmake --install puts the package where this Python finds it: its platlib (Debian's system
# Python: /usr/local/lib/python3.X/dist-packages). Override with -DDRLF_PYTHON_INSTALL_DIR=...
if(NOT DEFINED DRLF_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
    OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(DRLF_PYTHON_INSTALL_DIR "${_platlib}" CACHE PATH "Where cmake --install puts the drlf package")
endif()
install(TARGETS drlf_python LIBRARY DESTINATION ${DRLF_PYTHON_INSTALL_DIR}/drlf)
list(TRANSFORM DRLF_PYTHON_FILES PREPEND drlf/)
install(FILES ${DRLF_PYTHON_FILES} DESTINATION ${DRLF_PYTHON_INSTALL_DIR}/drlf)

if(DRLF_BUILD_TESTS)
  # The pytest suite, run from the build tree (python/tests; docs/python.md).
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};DRLF_DATA_DIR=${DRLF_SHARED_DATA_DIR};DRLF_CLI=$<TARGET_FILE:drlf>;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 300)
endif()

# The Python package `ehss`: the compiled module _ehss (pybind11) over the core libraries, and
# the pure-Python half (ehss/__init__.py, the type stub). Both land in build/<preset>/python/ehss,
# a package directory: PYTHONPATH=build/ci/python makes `import ehss` work from the build tree.
# The .deb installs the package into Debian's dist-packages (/usr/lib/python3/dist-packages/ehss).
set(EHSS_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(EHSS_PYTHON_PACKAGE_DIR ${EHSS_PYTHON_DIR}/ehss)

pybind11_add_module(_ehss MODULE src/Module.cpp src/Convert.cpp src/Study.cpp)
target_link_libraries(_ehss PRIVATE ehss_session ehss_calibrate ehss_io ehss_experiment ehss_warnings)
set_target_properties(_ehss PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${EHSS_PYTHON_PACKAGE_DIR})

set(_py_files __init__.py _ehss.pyi py.typed)
foreach(_f ${_py_files})
  configure_file(ehss/${_f} ${EHSS_PYTHON_PACKAGE_DIR}/${_f} COPYONLY)
endforeach()
list(TRANSFORM _py_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ehss/)

set(EHSS_PYTHON_INSTALL_DIR lib/python3/dist-packages/ehss)
install(TARGETS _ehss LIBRARY DESTINATION ${EHSS_PYTHON_INSTALL_DIR})
install(FILES ${_py_files} DESTINATION ${EHSS_PYTHON_INSTALL_DIR})

if(EHSS_BUILD_TESTS AND TARGET ehss-cli)
  set(_rt ${CMAKE_BINARY_DIR}/xdg-runtime)
  file(MAKE_DIRECTORY ${_rt})
  add_test(NAME python_ehss
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # RUN_SERIAL: one test measures that two Python threads run the engine in parallel.
  set_tests_properties(python_ehss PROPERTIES LABELS python TIMEOUT 600 RUN_SERIAL TRUE
    ENVIRONMENT "PYTHONPATH=${EHSS_PYTHON_DIR};EHSS_CLI=$<TARGET_FILE:ehss-cli>;XDG_RUNTIME_DIR=${_rt};PYTHONDONTWRITEBYTECODE=1")
  # The student's notebook, executed by nbconvert on the python3 kernel (fails on any cell
  # error), rendered to HTML; figures and outputs in build/<preset>/examples.
  set(_nb_out ${CMAKE_BINARY_DIR}/examples)
  add_test(NAME python_notebook
           COMMAND sh ${PROJECT_SOURCE_DIR}/examples/run-notebook.sh ${Python3_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/examples/alpha-tradeoff.ipynb ${_nb_out}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # RUN_SERIAL: the notebook's sweeps take both cores, as python_ehss's timing test does.
  set_tests_properties(python_notebook PROPERTIES LABELS python TIMEOUT 600 RUN_SERIAL TRUE
    ENVIRONMENT "PYTHONPATH=${EHSS_PYTHON_DIR};XDG_RUNTIME_DIR=${_rt};JUPYTER_RUNTIME_DIR=${_rt}/jupyter;PYTHONDONTWRITEBYTECODE=1")
endif()

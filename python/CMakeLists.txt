# The `celkit` Python module (pybind11, numpy), built by default: Debian's pybind11-dev, python3-dev and
# python3-numpy (tools/setup.sh). It is built for Debian's /usr/bin/python3, whose dist-packages hold
# numpy (a python3 earlier on PATH, e.g. pyenv's, has not), and installed under the prefix as
# lib/python3/dist-packages (Debian's path for /usr; elsewhere put it on PYTHONPATH).
if(CELKIT_SANITIZE)
  # A sanitized extension needs the ASan runtime preloaded into an uninstrumented interpreter; the
  # engine it wraps is covered by the sanitizer suite itself.
  message(STATUS "celkit: the Python module is not built with CELKIT_SANITIZE (see python/CMakeLists.txt)")
  return()
endif()
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(WARNING "celkit's Python module is not built: it needs pybind11-dev and python3-dev (tools/setup.sh)")
  return()
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import numpy" RESULT_VARIABLE CELKIT_NUMPY_MISSING
                OUTPUT_QUIET ERROR_QUIET)
if(CELKIT_NUMPY_MISSING)
  message(WARNING "celkit's Python module is not built: ${Python_EXECUTABLE} has no numpy (python3-numpy)")
  return()
endif()

# NO_EXTRAS: no LTO (minutes of link time on 2 cores) and no stripping.
pybind11_add_module(celkit_python NO_EXTRAS module.cpp arrays.cpp ${PROJECT_SOURCE_DIR}/tools/backend_policy.cpp)
set_target_properties(celkit_python PROPERTIES OUTPUT_NAME celkit)
target_include_directories(celkit_python PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(celkit_python PRIVATE celkit)
target_compile_definitions(celkit_python PRIVATE CELKIT_VERSION_TEXT="${PROJECT_VERSION}")
# pybind11's headers are not -Wshadow / -Wconversion clean.
target_compile_options(celkit_python PRIVATE -Wno-shadow -Wno-conversion)
set(CELKIT_PYTHON_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "where the Python module is installed, under the prefix")
install(TARGETS celkit_python LIBRARY DESTINATION ${CELKIT_PYTHON_DIR})
set(CELKIT_PYTHON_BUILT ON PARENT_SCOPE)
set(CELKIT_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

# pivol: a CPU renderer for light transport in participating media.
cmake_minimum_required(VERSION 3.20)
project(pivol VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra)
# Sanitizer builds (make check-sanitize): address + undefined behaviour, or thread.
set(PIVOL_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")
if(PIVOL_SANITIZE)
  add_compile_options(-fsanitize=${PIVOL_SANITIZE} -fno-omit-frame-pointer)
  if(PIVOL_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${PIVOL_SANITIZE})
endif()
option(PIVOL_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(PIVOL_FUZZ AND PIVOL_SANITIZE MATCHES "undefined")
  # oneTBB's concurrent_hash_map, inlined into pivol through OpenVDB, casts sentinel pointers
  # (clang's alignment check flags them): recoverable, so tools/ubsan.supp can silence them.
  add_compile_options(-fsanitize-recover=alignment)
endif()

# --- dependencies (Debian 12 packages; the Makefile installs them) -------------------------
find_package(TBB CONFIG REQUIRED)              # before OpenVDB: its folder ships a FindTBB
find_package(embree 3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)          # EXR files (core/image/exr_file.cpp)
find_package(PNG REQUIRED)                     # PNG files (core/image/png_file.cpp)
find_package(ZLIB REQUIRED)                    # gzipped pbrt-v4 scenes (core/scene/pbrt/pbrt_tokenizer.cpp)
find_package(OpenImageIO CONFIG REQUIRED)      # only in the module libpivol_oiio.so (below)
# Debian's OpenImageIO target names /usr/include/opencv4, which libopenimageio-dev does not
# install; drop it so that generation does not fail.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_inc EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
# OpenVDB has no config package, only a Find module (which needs Boost iostreams).
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

# The Python module (python/, docs/python.md): on by default where Debian's pybind11 is
# installed, off in sanitizer and fuzz builds, whose runtimes a plain python3 cannot load. Its
# shared object links the static libraries below, so they are compiled position-independent;
# -fno-semantic-interposition keeps calls inside them as direct (and inlinable) as without.
# Debian's interpreter, which sees Debian's numpy and pytest (a python3 earlier on PATH may not).
if(EXISTS /usr/bin/python3 AND NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND NOT PIVOL_SANITIZE AND NOT PIVOL_FUZZ)
  set(_python_default ON)
else()
  set(_python_default OFF)
endif()
option(PIVOL_PYTHON "Build the Python module (import pivol); needs pybind11-dev and python3-dev" ${_python_default})
if(PIVOL_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# --- libraries -------------------------------------------------------------------------------
file(GLOB_RECURSE PIVOL_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
list(FILTER PIVOL_CORE_SOURCES EXCLUDE REGEX "core/image/oiio/")
add_library(pivol_core STATIC ${PIVOL_CORE_SOURCES})
target_include_directories(pivol_core PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(pivol_core PUBLIC GLM_FORCE_XYZW_ONLY PIVOL_VERSION="${PROJECT_VERSION}")
target_link_libraries(pivol_core PUBLIC glm::glm TBB::tbb nlohmann_json::nlohmann_json
                      PRIVATE OpenEXR::OpenEXR PNG::PNG ZLIB::ZLIB ${CMAKE_DL_LIBS} OpenVDB::openvdb tinyobjloader::tinyobjloader)

# Everything pivol still does with OpenImageIO (images in formats other than EXR and PNG, the
# comparison strip's colour map and text), in a module that pivol dlopen()s only when needed:
# Debian's OpenImageIO loads some 250 shared libraries, 0.5-1 s per process
# (core/image/oiio/api.h). Built into bin/, beside the executables that look for it there.
add_library(pivol_oiio MODULE core/image/oiio/module.cpp)
target_include_directories(pivol_oiio PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(pivol_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(pivol_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                      CXX_VISIBILITY_PRESET hidden)

file(GLOB PIVOL_ACCEL_SOURCES CONFIGURE_DEPENDS accel/*.cpp)
add_library(pivol_accel STATIC ${PIVOL_ACCEL_SOURCES})
target_link_libraries(pivol_accel PUBLIC pivol_core PRIVATE embree)

file(GLOB_RECURSE PIVOL_INTEGRATOR_SOURCES CONFIGURE_DEPENDS integrators/*.cpp)
add_library(pivol_integrators STATIC ${PIVOL_INTEGRATOR_SOURCES})
target_link_libraries(pivol_integrators PUBLIC pivol_accel)

# The subcommands (render, compare, diff) and what they share, RenderSession first: one
# library that the executable and the tests both link, so tests drive the real code.
file(GLOB PIVOL_APP_SOURCES CONFIGURE_DEPENDS apps/*.cpp)
list(FILTER PIVOL_APP_SOURCES EXCLUDE REGEX "apps/main\\.cpp$")
add_library(pivol_app STATIC ${PIVOL_APP_SOURCES})
target_link_libraries(pivol_app PUBLIC pivol_integrators CLI11::CLI11 PRIVATE Imath::Imath)  # Imath: report.html's half floats
# pivol compare's page (apps/compare_page.html) as a string the binary carries: a header
# generated into the build folder at configure time, and again whenever the page changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/compare_page.html)
file(READ ${CMAKE_SOURCE_DIR}/apps/compare_page.html PIVOL_COMPARE_PAGE_HTML)
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/apps/compare_page_html.h
     CONTENT "// Generated from apps/compare_page.html by CMakeLists.txt; edit that file.\n#pragma once\nnamespace pivol {\ninline constexpr const char* k_compare_page_html = R\"PIVOLPAGE(@PIVOL_COMPARE_PAGE_HTML@)PIVOLPAGE\";\n}\n" @ONLY)
target_include_directories(pivol_app PRIVATE ${CMAKE_BINARY_DIR}/generated)

# MPI (optional, on by default when found): `mpiexec -n N pivol render` renders one image on N
# processes (apps/mpi/). Without it pivol builds and behaves as before, and refuses to run as
# several MPI ranks.
# pivol calls MPI's C API from C++ (the CXX component, without the deprecated C++ bindings).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(PIVOL_MPI "Distributed rendering with MPI (mpiexec -n N pivol render); needs libmpich-dev" ${MPI_CXX_FOUND})
if(PIVOL_MPI)
  find_package(MPI COMPONENTS CXX REQUIRED)
  file(GLOB PIVOL_MPI_SOURCES CONFIGURE_DEPENDS apps/mpi/*.cpp)
  target_sources(pivol_app PRIVATE ${PIVOL_MPI_SOURCES})
  target_compile_definitions(pivol_app PRIVATE PIVOL_MPI)
  target_link_libraries(pivol_app PUBLIC MPI::MPI_CXX)
endif()

add_executable(pivol apps/main.cpp)
target_link_libraries(pivol PRIVATE pivol_app)
add_dependencies(pivol pivol_oiio)

if(PIVOL_PYTHON)
  pybind11_add_module(pivol_python python/pivol_module.cpp)
  set_target_properties(pivol_python PROPERTIES OUTPUT_NAME pivol LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(pivol_python PRIVATE pivol_app)
  # `make install` (cmake --install) puts it where that interpreter finds modules.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import site; print(site.getsitepackages()[0])"
                  OUTPUT_VARIABLE PIVOL_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
  install(TARGETS pivol_python LIBRARY DESTINATION ${PIVOL_PYTHON_SITE})
endif()
install(TARGETS pivol RUNTIME DESTINATION bin)
install(TARGETS pivol_oiio LIBRARY DESTINATION bin)

# Writes the grids of scenes/stress/grids/ (committed; rebuild them with
# `cmake --build build --target make_stress_vdbs && build/bin/make_stress_vdbs scenes/stress/grids`).
add_executable(make_stress_vdbs EXCLUDE_FROM_ALL tools/make_stress_vdbs.cpp)
target_link_libraries(make_stress_vdbs PRIVATE OpenVDB::openvdb)
# Writes the 2,000^3-voxel, 1 %-active grid of scenes/large/sparse_cloud.json (make sparse-stress).
add_executable(make_sparse_vdb EXCLUDE_FROM_ALL tools/make_sparse_vdb.cpp)
target_link_libraries(make_sparse_vdb PRIVATE OpenVDB::openvdb)
# Writes the VDB fuzzer's seed corpus (make fuzz builds and runs it).
add_executable(make_vdb_seeds EXCLUDE_FROM_ALL tools/make_vdb_seeds.cpp)
target_link_libraries(make_vdb_seeds PRIVATE OpenVDB::openvdb)

# --- fuzz targets (make fuzz; clang only) ---------------------------------------------------
if(PIVOL_FUZZ)
  # Coverage instrumentation for the libraries too, or the fuzzer is blind to them.
  target_compile_options(pivol_core PRIVATE -fsanitize=fuzzer-no-link)
  foreach(target fuzz_scene fuzz_ply fuzz_obj fuzz_vdb fuzz_exr fuzz_pbrt)
    add_executable(${target} tests/fuzz/${target}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    # pivol_app: tests/fuzz/untrusted_input.h reads the film state that merge and --resume read.
    target_link_libraries(${target} PRIVATE pivol_app)
  endforeach()
endif()

# --- tests -----------------------------------------------------------------------------------
option(PIVOL_BUILD_TESTS "Build the test suite" ON)
if(PIVOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

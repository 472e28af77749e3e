# Every dependency is a Debian 12 package (scripts/setup installs them); docs/architecture.md §11
# lists the traps.
find_package(embree 3.13 CONFIG REQUIRED)           # target: embree (no namespace)
find_package(TBB CONFIG REQUIRED COMPONENTS tbb)    # TBB::tbb
find_package(OpenImageIO 2.4 CONFIG REQUIRED)       # OpenImageIO::OpenImageIO
find_package(glm CONFIG REQUIRED)                   # glm::glm
find_package(tomlplusplus 3 CONFIG REQUIRED)        # tomlplusplus::tomlplusplus (linked, not header-only)
find_package(CLI11 CONFIG REQUIRED)                 # CLI11::CLI11, included by src/app/main.cpp only
find_package(fmt CONFIG REQUIRED)                   # fmt::fmt
find_package(Boost 1.74 CONFIG REQUIRED)            # Boost::headers (Math root bracketing)
find_package(nlohmann_json 3 CONFIG REQUIRED)      # nlohmann_json::nlohmann_json (batch results.json)
find_package(assimp CONFIG REQUIRED)                # assimp::assimp (5.2.4; ask no version, docs/architecture.md §11)
find_package(ZLIB REQUIRED)                         # ZLIB::ZLIB (PNG image data deflated in parallel)
find_package(PNG REQUIRED)                          # PNG::PNG (libpng: PNG output without OpenImageIO)
find_package(hwy 1.0 CONFIG REQUIRED)               # hwy::hwy (Google Highway 1.0.3: the SIMD of expr/batch_*)
# cpp-httplib 0.11 (`zeroset view`'s server): Debian ships no CMake config, only cpp-httplib.pc,
# whose Cflags carry the defines the library was built with (docs/view.md says why this library).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib>=0.11)
# The Python module (src/python/, docs/python.md): pybind11 2.10 (pybind11-dev) against Debian's
# python3 (python3-dev, python3-numpy), never a python3 earlier on PATH (pyenv: other headers,
# no numpy). Off under the sanitizers: an ASan module loads into python only with the runtime
# LD_PRELOADed, so the asan, tsan and fuzz builds leave it out. ZS_PYTHON=OFF skips it anywhere.
find_program(ZS_PYTHON_EXECUTABLE python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(zs_python_default OFF)
if(ZS_PYTHON_EXECUTABLE AND NOT ZS_SANITIZE AND NOT ZS_TSAN AND NOT ZS_FUZZ)
  set(Python3_EXECUTABLE ${ZS_PYTHON_EXECUTABLE})
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 2.10 CONFIG)
    if(pybind11_FOUND)
      set(zs_python_default ON)
    endif()
  endif()
endif()
option(ZS_PYTHON "Build the Python module zeroset (pybind11)" ${zs_python_default})
if(ZS_PYTHON AND NOT zs_python_default)
  message(FATAL_ERROR "ZS_PYTHON needs pybind11-dev and python3-dev (scripts/setup) and no sanitizer")
endif()
if(ZS_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(ZS_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()

# OpenImageIO's exported target lists /usr/include/opencv4 even when libopencv-core-dev is absent,
# which makes the generate step fail. scripts/setup installs that package; this filter keeps a
# machine without it working too.
foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
  if(_dirs)
    set(_kept "")
    foreach(_d IN LISTS _dirs)
      if(EXISTS "${_d}")
        list(APPEND _kept "${_d}")
      endif()
    endforeach()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_kept}")
  endif()
endforeach()

# The Python module `zeroset` (docs/python.md): pybind11 over the app layer, the top of the
# dependency rule beside app/main (docs/architecture.md §3). Built into build/<preset>/python/,
# so `PYTHONPATH=build/release/python python3 -c "import zeroset"` imports it from the build tree.
pybind11_add_module(zs_python MODULE module.cpp arrays.cpp render_binding.cpp compare_binding.cpp
                    interrupt.cpp)
target_link_libraries(zs_python PRIVATE zs_app zs_image_module)
target_include_directories(zs_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
set_target_properties(zs_python PROPERTIES OUTPUT_NAME zeroset
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
# Textures and environment images go through the image module zeroset-oiio.so, which the Python
# module finds where the executable's is, in the build tree (../zeroset-oiio.so) or installed
# (lib/zeroset/ under the same prefix): src/python/module.cpp.
add_dependencies(zs_python zeroset-oiio)
# Installed into the Python site directory under the install prefix that this python3 searches
# (Debian: lib/python3/dist-packages or lib/python3.11/dist-packages), else site-packages.
if(NOT DEFINED ZS_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sys\nprefix = sys.argv[1].rstrip('/') + '/'\nfor d in sys.path:\n    if d.startswith(prefix) and d.endswith(('dist-packages', 'site-packages')):\n        print(d[len(prefix):]); break\nelse:\n    print('lib/python%d.%d/site-packages' % sys.version_info[:2])"
      ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE zs_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(ZS_PYTHON_INSTALL_DIR ${zs_site} CACHE STRING
      "Where cmake --install puts the Python module, relative to the prefix")
endif()
install(TARGETS zs_python LIBRARY DESTINATION ${ZS_PYTHON_INSTALL_DIR})
# The installed image module seen from the installed Python module (whatever --prefix says).
file(RELATIVE_PATH zs_installed_image_module /prefix/${ZS_PYTHON_INSTALL_DIR}
     /prefix/lib/zeroset/zeroset-oiio.so)
target_compile_definitions(zs_python PRIVATE ZS_VERSION="${PROJECT_VERSION}"
  ZS_INSTALLED_IMAGE_MODULE="${zs_installed_image_module}")

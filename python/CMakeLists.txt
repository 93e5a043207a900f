# The Python module (python/blocksim): a package directory with the compiled _blocksim next to
# the pure-Python part. In the build tree it is build/python/blocksim, so
#   PYTHONPATH=build/python python3 -c "import blocksim"
# works without installing; cmake --install puts it in the interpreter's site directory.
pybind11_add_module(_blocksim module.cpp python_block.cpp animate.cpp interruptible.cpp)
# python_block.cpp: the block type "python" (blocks written in Python), registered with the
# built-in types when the module is imported.
# The engine comes from libblocksim.so (blocksim/CMakeLists.txt): Python loads extension modules
# RTLD_LOCAL, so a block plugin loaded from Python resolves the engine's symbols in that shared
# library, the one copy the module uses too.
target_link_libraries(_blocksim PRIVATE blocksim_shared pugixml::pugixml blocksim_warnings)
# animate.cpp: blocksim.animate draws through the animation library (anim/render.h), a static
# archive linked into the module, so it is compiled position-independent.
target_link_libraries(_blocksim PRIVATE blocksim_anim)
set_target_properties(blocksim_anim PROPERTIES POSITION_INDEPENDENT_CODE ON)
set_target_properties(_blocksim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/blocksim)
if(TARGET blocksim_mat)
  # to_mat (engine/output/mat_output.h) loads the .mat plugin (engine/output/mat_plugin/) from
  # the module's own directory: a copy of it goes next to _blocksim, in the build tree and when
  # installed.
  add_dependencies(_blocksim blocksim_mat)
  add_custom_command(TARGET _blocksim POST_BUILD COMMAND ${CMAKE_COMMAND} -E copy_if_different
    $<TARGET_FILE:blocksim_mat> ${CMAKE_CURRENT_BINARY_DIR}/blocksim/)
endif()

file(GLOB BLOCKSIM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/blocksim/*.py)
foreach(src ${BLOCKSIM_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  configure_file(${src} ${CMAKE_CURRENT_BINARY_DIR}/blocksim/${name} COPYONLY)
endforeach()

# The interpreter's site directory relative to the install prefix (Debian, prefix /usr/local:
# lib/python3.11/dist-packages), so `cmake --install build --prefix P` stays inside P.
if(NOT DEFINED BLOCKSIM_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
    "import os, sys, sysconfig
p = sysconfig.get_path('platlib')
for pre in (r'${CMAKE_INSTALL_PREFIX}', sys.prefix, sys.base_prefix):
    if os.path.commonpath([p, pre]) == os.path.normpath(pre):
        print(os.path.relpath(p, pre)); break
else:
    print('lib/python%d.%d/site-packages' % sys.version_info[:2])"
    OUTPUT_VARIABLE _py_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(BLOCKSIM_PYTHON_INSTALL_DIR ${_py_site} CACHE STRING
      "Where cmake --install puts the blocksim package, relative to the install prefix")
endif()
# Installed, the module finds libblocksim.so in the prefix's libdir, relative to its own directory:
# first in a wheel's own copy (`pip install .`, pyproject.toml: the package directory holds a small
# prefix, LIBDIR/libblocksim.so and DATADIR/blocksim/diagrams), then in the prefix of
# `cmake --install`, then in that of the Debian package (cmake/package.cmake).
include(GNUInstallDirs)
set(BLOCKSIM_PYTHON_DEB_DIR lib/python3/dist-packages)  # Debian's directory for modules of /usr
file(RELATIVE_PATH _blocksim_py_lib_rel /${BLOCKSIM_PYTHON_INSTALL_DIR}/blocksim /${CMAKE_INSTALL_LIBDIR})
file(RELATIVE_PATH _blocksim_deb_lib_rel /${BLOCKSIM_PYTHON_DEB_DIR}/blocksim /${CMAKE_INSTALL_LIBDIR})
set(_blocksim_py_rpath "$ORIGIN/${CMAKE_INSTALL_LIBDIR}" "$ORIGIN/${_blocksim_py_lib_rel}")
if(NOT _blocksim_deb_lib_rel STREQUAL _blocksim_py_lib_rel)
  list(APPEND _blocksim_py_rpath "$ORIGIN/${_blocksim_deb_lib_rel}")
endif()
set_target_properties(_blocksim PROPERTIES INSTALL_RPATH "${_blocksim_py_rpath}")
# The module's directory below the prefix, read when installing: BLOCKSIM_PYTHON_INSTALL_DIR,
# unless the install sets BLOCKSIM_PYTHON_DIR (the Debian package sets Debian's dist-packages).
install(CODE "if(NOT DEFINED BLOCKSIM_PYTHON_DIR)
  set(BLOCKSIM_PYTHON_DIR \"${BLOCKSIM_PYTHON_INSTALL_DIR}\")
endif()")
install(TARGETS _blocksim LIBRARY DESTINATION \${BLOCKSIM_PYTHON_DIR}/blocksim)
if(TARGET blocksim_mat)
  install(TARGETS blocksim_mat LIBRARY DESTINATION \${BLOCKSIM_PYTHON_DIR}/blocksim)
endif()
install(FILES ${BLOCKSIM_PY_SOURCES} DESTINATION \${BLOCKSIM_PYTHON_DIR}/blocksim)

# The wheel of `pip install .` (setup.py): `cmake --install BUILD --component blocksim_wheel
# --prefix DIR` writes DIR/blocksim, the whole package: the module, libblocksim.so and the .mat
# plugin in blocksim/LIBDIR, the thesis diagrams in blocksim/DATADIR/blocksim/diagrams (where
# engine::installed_diagrams_dir() finds them from libblocksim.so). Not part of a plain install.
install(TARGETS _blocksim LIBRARY DESTINATION blocksim
  COMPONENT blocksim_wheel EXCLUDE_FROM_ALL)
install(TARGETS blocksim_shared LIBRARY DESTINATION blocksim/${CMAKE_INSTALL_LIBDIR}
  COMPONENT blocksim_wheel EXCLUDE_FROM_ALL NAMELINK_SKIP)
if(TARGET blocksim_mat)
  install(TARGETS blocksim_mat LIBRARY DESTINATION blocksim/${CMAKE_INSTALL_LIBDIR}
    COMPONENT blocksim_wheel EXCLUDE_FROM_ALL)
endif()
install(FILES ${BLOCKSIM_PY_SOURCES} DESTINATION blocksim
  COMPONENT blocksim_wheel EXCLUDE_FROM_ALL)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/diagrams/
  DESTINATION blocksim/${CMAKE_INSTALL_DATADIR}/blocksim/diagrams
  COMPONENT blocksim_wheel EXCLUDE_FROM_ALL)
# The pytest suite is registered from tests/python (after enable_testing).

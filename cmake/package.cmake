# `cpack -G DEB` in the build tree (after the build): blocksim_<version>_<arch>.deb, everything a
# plain install has (cmake/install.cmake; python/CMakeLists.txt; the man page and the bash
# completion, cli/CMakeLists.txt) under /usr, the Python module in Debian's
# /usr/lib/python3/dist-packages. Its Depends: the shared libraries' packages as
# dpkg-shlibdeps finds them (dpkg-dev), and the interpreter and numpy the module needs.
set(CPACK_PACKAGE_NAME blocksim)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "block-diagram simulation engine: the blocksim command, C++ library and Python module")
set(CPACK_PACKAGE_DESCRIPTION
  "blocksim simulates block diagrams written in XML, C++ or Python (continuous states with\n\
SUNDIALS CVODE, discrete blocks, events), writes CSV, JSON and MATLAB files, plots figures,\n\
sweeps parameters and renders animations. The package holds the command, the shared library\n\
with its headers and CMake package, the Python module and the thesis diagrams, which the\n\
command and the module find by their path below /usr/share/blocksim/diagrams.")
set(CPACK_PACKAGE_CONTACT "blocksim maintainers <blocksim@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # blocksim_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The module is built for this interpreter's minor version (its file name says cpython-3XY).
if(TARGET _blocksim)
  math(EXPR _next_minor "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), \
python3 (<< ${Python3_VERSION_MAJOR}.${_next_minor}), python3-numpy")
endif()
# What the command calls at run time (figures: gnuplot; animations: ffmpeg and three.js), and
# what find_package(blocksim) needs to build against the headers.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "gnuplot-nox, ffmpeg, libjs-three, cmake, g++, libeigen3-dev, libsundials-dev, libboost-graph-dev, libpugixml-dev, libmuparser-dev")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-scipy, python3-matplotlib, graphviz")
# The Python module goes to Debian's directory (python/CMakeLists.txt reads it when installing).
set(CPACK_CUSTOM_INSTALL_VARIABLES "BLOCKSIM_PYTHON_DIR=lib/python3/dist-packages")
include(CPack)

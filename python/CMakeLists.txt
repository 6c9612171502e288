# The Python module `omninav` (pybind11): <build>/python/omninav holds the package
# (__init__.py and the compiled _omninav), so PYTHONPATH=<build>/python imports it from the build
# tree; `cmake --install` puts it in <prefix>/${OMNINAV_PYTHON_INSTALL_DIR}.
pybind11_add_module(_omninav module.cc)
target_link_libraries(_omninav PRIVATE omninav::pipeline omninav::report omninav::camera
                      omninav::common opencv_imgproc omninav_warnings)
target_compile_definitions(_omninav PRIVATE OMNINAV_VERSION="${PROJECT_VERSION}")
set(package_dir ${CMAKE_BINARY_DIR}/python/omninav)
set_target_properties(_omninav PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
configure_file(omninav/__init__.py ${package_dir}/__init__.py COPYONLY)

set(OMNINAV_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python package omninav, relative to the prefix")
install(TARGETS _omninav LIBRARY DESTINATION ${OMNINAV_PYTHON_INSTALL_DIR}/omninav)
install(FILES omninav/__init__.py DESTINATION ${OMNINAV_PYTHON_INSTALL_DIR}/omninav)

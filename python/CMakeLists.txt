# The Python module `avis` (pybind11): build/python/avis/ holds __init__.py and the extension
# _avis, so that PYTHONPATH=build/python makes `import avis` work from the build tree.
# NO_EXTRAS: no link-time optimisation (serial LTO of the whole library costs minutes, for nothing
# measurable: the time is spent in the libraries).
pybind11_add_module(_avis NO_EXTRAS module.cpp)
target_link_libraries(_avis PRIVATE avis_api)
set(AVIS_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set_target_properties(_avis PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/avis)
add_custom_command(TARGET _avis POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/avis/__init__.py
                           ${CMAKE_CURRENT_BINARY_DIR}/avis/__init__.py)

# `cmake --install build --prefix P`: the avis binary (P/bin), the libraries (P/lib), the public
# headers of each library folder (P/include/avis/<folder>/, internal/ headers excluded) and the
# CMake package (P/lib/cmake/avis): `find_package(avis CONFIG REQUIRED)` gives avis::core,
# avis::bsp, avis::scanline, avis::shadowvol, avis::warnock, avis::api and avis::avis (all of them).
include(CMakePackageConfigHelpers)

set(AVIS_LIBRARY_FOLDERS core bsp scanline shadowvol warnock api)
# Position-independent code: the static libraries also go into shared objects (the Python module,
# a consumer's plug-in).
foreach(folder ${AVIS_LIBRARY_FOLDERS})
  set_target_properties(avis_${folder} PROPERTIES EXPORT_NAME ${folder} POSITION_INDEPENDENT_CODE ON)
  add_library(avis::${folder} ALIAS avis_${folder})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/avis/${folder}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "internal" EXCLUDE)
endforeach()
list(TRANSFORM AVIS_LIBRARY_FOLDERS PREPEND avis_ OUTPUT_VARIABLE AVIS_LIBRARY_TARGETS)

# avis::avis: every library, for a consumer that does not want to choose.
add_library(avis_all INTERFACE)
set_target_properties(avis_all PROPERTIES EXPORT_NAME avis)
target_link_libraries(avis_all INTERFACE ${AVIS_LIBRARY_TARGETS})
add_library(avis::avis ALIAS avis_all)

install(TARGETS ${AVIS_LIBRARY_TARGETS} avis_all EXPORT avisTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS avis RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(AVIS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/avis)
install(EXPORT avisTargets NAMESPACE avis:: DESTINATION ${AVIS_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/avisConfig.cmake.in ${PROJECT_BINARY_DIR}/avisConfig.cmake
                              INSTALL_DESTINATION ${AVIS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/avisConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/avisConfig.cmake ${PROJECT_BINARY_DIR}/avisConfigVersion.cmake
        DESTINATION ${AVIS_CMAKE_DIR})

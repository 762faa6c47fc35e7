# avis_core: the shared pipeline (top of core/), mesh and scene I/O (io/) and exact coverage
# (exact/). Every .cpp under this folder belongs to it.
file(GLOB_RECURSE AVIS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT AVIS_OPENMESH_BUILT)
  list(REMOVE_ITEM AVIS_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io/mesh_importer.cpp)
endif()
add_library(avis_core STATIC ${AVIS_CORE_SOURCES})
# Headers are included as "core/...", "bsp/...": the source tree, or include/avis when installed.
target_include_directories(avis_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/avis>)
target_link_libraries(avis_core PUBLIC CGAL::CGAL glm::glm nlohmann_json::nlohmann_json TBB::tbb
                                       PNG::PNG Threads::Threads)
target_compile_definitions(avis_core PUBLIC AVIS_VERSION="${PROJECT_VERSION}" GLM_FORCE_CXX17)
if(AVIS_OPENMESH_BUILT)
  target_link_libraries(avis_core PUBLIC OpenMeshCore)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/io/om_format.cpp PROPERTIES COMPILE_DEFINITIONS AVIS_HAVE_OPENMESH)
endif()
if(AVIS_EXR_BUILT)
  target_link_libraries(avis_core PRIVATE OpenEXR::OpenEXR)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/io/exr.cpp PROPERTIES COMPILE_DEFINITIONS AVIS_HAVE_OPENEXR)
endif()
if(AVIS_CAIRO_BUILT)
  target_link_libraries(avis_core PRIVATE PkgConfig::CAIRO)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/io/lines_pdf.cpp PROPERTIES COMPILE_DEFINITIONS AVIS_HAVE_CAIRO)
endif()

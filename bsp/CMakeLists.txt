# avis_bsp: the BSP tree (exact plane-based construction, painter's and front-to-back traversal).
file(GLOB AVIS_BSP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(avis_bsp STATIC ${AVIS_BSP_SOURCES})
target_link_libraries(avis_bsp PUBLIC avis_core)

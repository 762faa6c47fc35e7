# avis_shadowvol: cast shadows (the course's "ombres portées"): shadow-volume polygons with the
# per-sample counter and the exact split of the VisibleMap, and the two-pass z-buffer (shadow
# map). Every .cpp in this folder belongs to it.
file(GLOB AVIS_SHADOWVOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(avis_shadowvol STATIC ${AVIS_SHADOWVOL_SOURCES})
target_link_libraries(avis_shadowvol PUBLIC avis_core)

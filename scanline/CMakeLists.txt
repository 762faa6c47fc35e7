# avis_scanline: the scanline hidden-surface algorithm (Watkins 1970; the course's "algorithme à
# balayage de lignes"). Every .cpp in this folder belongs to it.
file(GLOB AVIS_SCANLINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(avis_scanline STATIC ${AVIS_SCANLINE_SOURCES})
target_link_libraries(avis_scanline PUBLIC avis_core)

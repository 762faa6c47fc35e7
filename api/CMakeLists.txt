# avis_api: what every front end (the avis command, the Python module) shares: the settings as the
# user gives them (flag values), checked with one set of messages; the algorithms by name; the
# render of a view (api/render.hpp). Every .cpp in this folder belongs to it.
file(GLOB AVIS_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(avis_api STATIC ${AVIS_API_SOURCES})
target_link_libraries(avis_api PUBLIC avis_bsp avis_scanline avis_shadowvol avis_warnock avis_core)

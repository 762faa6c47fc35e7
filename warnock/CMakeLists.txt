# avis_warnock: Warnock's area subdivision (1969; the course's "algorithmes opérant par
# subdivision"). Every .cpp in this folder belongs to it.
file(GLOB AVIS_WARNOCK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(avis_warnock STATIC ${AVIS_WARNOCK_SOURCES})
target_link_libraries(avis_warnock PUBLIC avis_core)

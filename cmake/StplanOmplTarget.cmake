# Finds OMPL and provides the target ompl::ompl. OMPL >= 1.7 exports that target itself; Debian's OMPL 1.5.2
# exports only OMPL_INCLUDE_DIRS / OMPL_LIBRARIES, which are wrapped once in an imported INTERFACE target.
# STPLAN_OMPL_DIR, when set (the installed stplanConfig.cmake sets it), is the OMPL config folder to use first:
# the one stplan was built against, so a consumer never mixes two OMPL libraries.
if(NOT TARGET ompl::ompl)
    if(STPLAN_OMPL_DIR AND EXISTS "${STPLAN_OMPL_DIR}")
        find_package(ompl REQUIRED CONFIG PATHS "${STPLAN_OMPL_DIR}" NO_DEFAULT_PATH)
    else()
        find_package(ompl REQUIRED)
    endif()
endif()
if(NOT TARGET ompl::ompl)
    add_library(ompl::ompl INTERFACE IMPORTED)
    set_target_properties(ompl::ompl PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
        INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()

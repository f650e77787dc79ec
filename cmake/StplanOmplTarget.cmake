# Debian's OMPL 1.5.2 exports only OMPL_INCLUDE_DIRS / OMPL_LIBRARIES and no target.
# Wrap them once in an imported INTERFACE target, ompl::ompl, as newer OMPL defines it.
if(NOT TARGET ompl::ompl)
    find_package(ompl REQUIRED)
    add_library(ompl::ompl INTERFACE IMPORTED)
    set_target_properties(ompl::ompl PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
        INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()

# stplan_add_library(MODULE SOURCE...): the library of one source folder, stplan_MODULE (file libstplan_MODULE),
# aliased stplan::MODULE and exported as MODULE, whose public headers are the folder's include/ (installed to the
# include directory). Private include folders and links are the caller's.
function(stplan_add_library module)
    add_library(stplan_${module} ${ARGN})
    add_library(stplan::${module} ALIAS stplan_${module})
    set_target_properties(stplan_${module} PROPERTIES EXPORT_NAME ${module} OUTPUT_NAME stplan_${module})
    target_include_directories(stplan_${module} PUBLIC
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()

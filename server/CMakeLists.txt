# svr-render (offline renderer) now; svr-server in a later issue.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render_tool/CMakeLists.txt)
    add_subdirectory(render_tool)
endif()

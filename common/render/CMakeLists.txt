# The ray-casting core (header-only, host-device: geometry.h camera.h transfer_function.h
# shading.h cut_node.h ray_caster.h), the cut builder, the CPU backend, the render API and the
# view JSON. Transfer-function presets are JSON files embedded at configure time.
set(svr_render_presets ct-bone ct-soft-tissue ct-lung ct-spike auto mri labels)
set(svr_presets_header ${CMAKE_CURRENT_BINARY_DIR}/generated/render/presets_data.h)
set(svr_presets_text "// Generated from common/render/presets/*.json by common/render/CMakeLists.txt.\n#pragma once\n\nnamespace svr {\n\nstruct EmbeddedPreset {\n    const char* name;\n    const char* text;\n};\n\ninline constexpr EmbeddedPreset kEmbeddedPresets[] = {\n")
foreach(preset ${svr_render_presets})
    set(file ${CMAKE_CURRENT_SOURCE_DIR}/presets/${preset}.json)
    file(READ ${file} text)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
    string(APPEND svr_presets_text "    {\"${preset}\", R\"svrjson(${text})svrjson\"},\n")
endforeach()
string(APPEND svr_presets_text "};\n\n} // namespace svr\n")
file(CONFIGURE OUTPUT ${svr_presets_header} CONTENT "${svr_presets_text}" @ONLY)

add_library(svr_render STATIC
    camera.cpp
    cpu_renderer.cpp
    cut.cpp
    depth_bounds.cpp
    frame_plan.cpp
    macro_cells.cpp
    patient_view.cpp
    presets.cpp
    specular_table.cpp
    renderer.cpp
    transfer_function.cpp
    view_json.cpp
    json_checks.cpp)
add_library(svr::render ALIAS svr_render)
target_include_directories(svr_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The core never reads errno: sqrtf and friends compile to one instruction, without the libm call
# for a negative argument that errno would need (the results are the same).
target_compile_options(svr_render PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-math-errno>)
target_link_libraries(svr_render
    PUBLIC svr::octree svr::volume svr::core nlohmann_json::nlohmann_json
    PRIVATE svr::warnings)

# The CUDA backend registers itself in renderer.cpp (makeRenderer) when it exists: it defines
# svr::cuda::makeCudaRenderer() in the svr_cuda_render library under common/cuda/.
if(SVR_ENABLE_CUDA AND EXISTS ${PROJECT_SOURCE_DIR}/common/cuda/cuda_renderer.cu)
    target_compile_definitions(svr_render PRIVATE SVR_WITH_CUDA_RENDERER=1)
    target_link_libraries(svr_render PUBLIC svr_cuda_render)
endif()

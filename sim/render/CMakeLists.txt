# sim/render: offscreen (OSMesa) pictures and videos of the arm and the rig, true vs estimated.
find_library(ARMTWIN_OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(ARMTWIN_OSMESA_INCLUDE GL/osmesa.h REQUIRED)
find_package(PNG REQUIRED)

add_library(armtwin_sim_render arm_view.cpp image.cpp osmesa_context.cpp render_job.cpp
                               scene_renderer.cpp video_writer.cpp)
add_library(armtwin::sim_render ALIAS armtwin_sim_render)
target_include_directories(armtwin_sim_render SYSTEM PRIVATE ${ARMTWIN_OSMESA_INCLUDE})
target_link_libraries(armtwin_sim_render PUBLIC armtwin::models armtwin::sim_truth armtwin::sim_io armtwin::root
                                                Eigen3::Eigen
                                         PRIVATE ${ARMTWIN_OSMESA_LIBRARY} PNG::PNG)

if(ARMTWIN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# models: the arm's URDF (anthropometry, joints) and the MuJoCo scenes derived from it.

# Debian's mujoco::mujoco target lists /usr/include/libqhull_r/ (from libqhull-dev) as an include
# directory, which CMake rejects when that package is absent; MuJoCo's public headers do not need
# it, so link the library directly through our own interface target.
if(NOT TARGET armtwin::mujoco)
  find_library(ARMTWIN_MUJOCO_LIBRARY NAMES mujoco REQUIRED)
  find_path(ARMTWIN_MUJOCO_INCLUDE mujoco/mujoco.h REQUIRED)
  add_library(armtwin_mujoco INTERFACE)
  add_library(armtwin::mujoco ALIAS armtwin_mujoco)
  target_link_libraries(armtwin_mujoco INTERFACE ${ARMTWIN_MUJOCO_LIBRARY})
  target_include_directories(armtwin_mujoco SYSTEM INTERFACE ${ARMTWIN_MUJOCO_INCLUDE})
endif()

add_library(armtwin_models arm_model.cpp scene.cpp)
add_library(armtwin::models ALIAS armtwin_models)
target_link_libraries(armtwin_models PUBLIC armtwin::root Eigen3::Eigen armtwin::mujoco
                                     PRIVATE urdfdom::urdfdom_model)

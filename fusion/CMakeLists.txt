# fusion: header-only filters (Mahony, Euler-angle EKF, Mahony-EKF), templates on the scalar.
# Computation only, shared verbatim by the host and the Cortex-M4F firmware (docs/fusion.md).
add_library(armtwin_fusion INTERFACE)
add_library(armtwin::fusion ALIAS armtwin_fusion)
target_link_libraries(armtwin_fusion INTERFACE Eigen3::Eigen armtwin::root)

# Flags for host targets that compile fusion code: no double may sneak into the float build.
set(ARMTWIN_FUSION_HOST_WARNINGS -Wdouble-promotion CACHE INTERNAL "")

if(ARMTWIN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

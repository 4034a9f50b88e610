# The animation engine's tests (src/body and src/anim): one executable, plus one of its own for
# the allocation test, whose replaced global operator new must affect nothing else.
add_executable(improv_anim_tests
  ../rig/skeleton_test.cpp
  ../rig/ik_test.cpp
  ../rig/deformation_test.cpp
  ../rig/rotation_curve_test.cpp
  action_library_test.cpp
  ease_test.cpp
  compositor_test.cpp
  body_test.cpp
  tempo_test.cpp
  buffer_test.cpp
  locomotion_test.cpp
  ik_blend_test.cpp
  humanoid_test.cpp
  examples_test.cpp
  imported_action_test.cpp
)
target_link_libraries(improv_anim_tests PRIVATE improv_anim improv_io GTest::gtest_main)
target_compile_definitions(improv_anim_tests PRIVATE IMPROV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(improv_anim_tests DISCOVERY_TIMEOUT 60)

add_executable(improv_alloc_tests alloc_test.cpp)
target_link_libraries(improv_alloc_tests PRIVATE improv_anim GTest::gtest_main)
gtest_discover_tests(improv_alloc_tests DISCOVERY_TIMEOUT 60)

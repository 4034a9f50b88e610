add_library(improv_anim
  action_library.cpp
  body.cpp
  body_state.cpp
  clock_pass.cpp
  composite_pass.cpp
  ease.cpp
  kinematics_pass.cpp
  locomotion.cpp
  root_motion.cpp
  sample_pass.cpp
  selection.cpp
  tempo.cpp
  world_pass.cpp
)
target_link_libraries(improv_anim PUBLIC improv_rig improv_signal)

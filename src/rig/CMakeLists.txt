add_library(improv_rig
  skeleton.cpp
  ik.cpp
  deformation.cpp
  retarget.cpp
  rotation_curve.cpp
)
target_link_libraries(improv_rig PUBLIC improv_lang)

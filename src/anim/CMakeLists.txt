add_library(improv_anim
  body.cpp
  compositor.cpp
  ease.cpp
  locomotion.cpp
  tempo.cpp
)
target_link_libraries(improv_anim PUBLIC improv_body improv_signal)

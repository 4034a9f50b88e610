add_library(improv_body
  skeleton.cpp
  ik.cpp
  deformation.cpp
)
target_link_libraries(improv_body PUBLIC improv_lang)

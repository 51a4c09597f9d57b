# Comparison of a replay trace with its plan.
add_library(validate
  src/diagnosis.cpp
  src/validate.cpp
)
add_library(graspless::validate ALIAS validate)
target_include_directories(validate PUBLIC include)
target_link_libraries(validate
  PUBLIC sim model
  PRIVATE graspless_build_flags)

add_executable(aoas
  main.cpp
)
target_link_libraries(aoas PRIVATE sky::core sky::export CLI11::CLI11 sky::warnings)

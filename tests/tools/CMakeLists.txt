graspless_add_test(cli_tests SOURCES cli_test.cpp LIBS model nlohmann_json::nlohmann_json)
add_dependencies(cli_tests graspless)

# SPDX-License-Identifier: Apache-2.0
# The editors' JSON Schemas (tools/schema) against every net and cell file the project ships, and against a
# corpus of wrong files that cellnet refuses (valijson, Debian libvalijson-dev: header-only).
find_path(CELLNET_VALIJSON_INCLUDE valijson/validator.hpp REQUIRED)
cellnet_add_test_binary(test_schemas schema cellnet::net cellnet::runtime yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(test_schemas SYSTEM PRIVATE ${CELLNET_VALIJSON_INCLUDE})
target_compile_definitions(test_schemas PRIVATE CELLNET_SCHEMA_DIR="${CMAKE_SOURCE_DIR}/tools/schema"
                                                CELLNET_WRONG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/wrong")

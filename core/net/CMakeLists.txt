# SPDX-License-Identifier: Apache-2.0
# The net as written and as compiled, its validation, macro expansion and loading, its file formats (src/io).
cellnet_add_core_library(net
  SOURCES
    src/net.cpp
    src/gate.cpp
    src/compiled_net.cpp
    src/condition.cpp
    src/derived_signal.cpp
    src/workflow.cpp
    src/identity.cpp
    src/validate.cpp
    src/load.cpp
    src/io/yaml_reader.cpp
    src/io/yaml_writer.cpp
    src/io/pnml_reader.cpp
    src/io/mcc_formula_reader.cpp
    src/io/pnml_writer.cpp
    src/io/xml_reader.cpp
    src/io/dot_writer.cpp
    src/io/table_writer.cpp
  PUBLIC cellnet::base
  PRIVATE yaml-cpp EXPAT::EXPAT)
